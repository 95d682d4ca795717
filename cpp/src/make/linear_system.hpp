// What make's solvers see of D(S) = P (spec section 7): a square sparse system A x = b
// with one right-hand side per channel, its starting point, and how its solution becomes
// the samples. BandSystem (model Paper) and AreaSystem (model Area) provide it.
#pragma once

#include <cstddef>
#include <vector>

#include "bixels/image.hpp"

namespace bixels {

class LinearSystem {
public:
    virtual ~LinearSystem() = default;

    virtual std::size_t size() const = 0;  // unknowns per channel
    virtual int channels() const = 0;
    // Vectors hold size() x channels() doubles, unknown-major.
    virtual const std::vector<double>& rhs() const = 0;
    virtual std::vector<double> start() const = 0;  // where the solvers begin
    // y = A x and y = A^T x, on `threads` threads.
    virtual void multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const = 0;
    virtual void multiply_transpose(const std::vector<double>& x, std::vector<double>& y,
                                    int threads) const = 0;
    // The samples of solution x into out (the pixels' size and channels).
    virtual void samples(const std::vector<double>& x, Image& out, int threads) const = 0;
    // shown = D(samples), for the residual of what make returns; (H, W, C) floats.
    virtual void display(const float* samples, float* shown, int threads) const = 0;
};

}  // namespace bixels
