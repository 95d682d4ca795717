// The equations make solves: D(S) = P restricted to the samples near boundaries. With
// B the pixels whose row of D = I + R is not the identity, S = P outside B and
//     (I + R_BB) S_B = P_B - R_B,outside P_outside,
// a square sparse system A x = b with C right-hand sides (one per channel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/display_operator.hpp"
#include "bixels/image.hpp"

namespace bixels {

class BandSystem {
public:
    BandSystem(const DisplayOperator& op, const Image& pixels);

    std::size_t size() const { return pixels_.size(); }  // unknowns per channel
    int channels() const { return channels_; }
    std::uint32_t pixel(std::size_t i) const { return pixels_[i]; }
    // Vectors hold size() x channels() doubles, unknown-major.
    const std::vector<double>& rhs() const { return b_; }
    std::vector<double> pixels_in_band() const;  // P_B, the paper's starting point

    // y = A x and y = A^T x, on `threads` threads.
    void multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const;
    void multiply_transpose(const std::vector<double>& x, std::vector<double>& y, int threads) const;

private:
    struct Sparse {  // compressed rows
        std::vector<std::size_t> start{0};
        std::vector<std::uint32_t> column;
        std::vector<double> weight;
    };
    void product(const Sparse& m, const std::vector<double>& x, std::vector<double>& y, int threads) const;

    const Image& p_;
    int channels_;
    std::vector<std::uint32_t> pixels_;
    Sparse a_, at_;
    std::vector<double> b_;
};

}  // namespace bixels
