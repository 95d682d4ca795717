// The equations make solves under the model Paper: D(S) = P restricted to the samples near
// boundaries (under Area, for the paper's iteration, every sample). With B the pixels whose
// row of D = I + R is not the identity, S = P outside B and
//     (I + R_BB) S_B = P_B - R_B,outside P_outside,
// a square sparse system A x = b with C right-hand sides (one per channel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/display_operator.hpp"
#include "bixels/image.hpp"
#include "make/linear_system.hpp"

namespace bixels {

class BandSystem final : public LinearSystem {
public:
    // op: a display operator, its rows kept as D - I. Samples marked in `pinned` (empty:
    // none) keep their pixel values: neither unknowns nor equations.
    BandSystem(const DisplayOperator& op, const Image& pixels, const std::vector<bool>& pinned = {});

    std::size_t size() const override { return pixels_.size(); }
    int channels() const override { return channels_; }
    const std::vector<double>& rhs() const override { return b_; }
    std::vector<double> start() const override;  // P_B, the paper's starting point
    void multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const override;
    void multiply_transpose(const std::vector<double>& x, std::vector<double>& y, int threads) const override;
    void samples(const std::vector<double>& x, Image& out, int threads) const override;
    void display(const float* samples, float* shown, int threads) const override;

private:
    struct Sparse {  // compressed rows
        std::vector<std::size_t> start{0};
        std::vector<std::uint32_t> column;
        std::vector<double> weight;
    };
    void product(const Sparse& m, const std::vector<double>& x, std::vector<double>& y, int threads) const;

    const DisplayOperator& op_;
    const Image& p_;
    int channels_;
    std::vector<std::uint32_t> pixels_;
    Sparse a_, at_;
    std::vector<double> b_;
};

}  // namespace bixels
