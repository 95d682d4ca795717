// The equations make solves under the model Area (spec section 7): D = F + R, with F the
// filter's average of the bilinear interpolant (separable, tridiagonal along each axis at
// scale 1: BilinearAxis) and R the filtered residue, non-zero only in the rows B of pixels
// whose footprint meets a boundary tile. Every sample is an unknown, but with Y = F S the
// system becomes Y + R F^-1 Y = P: Y = P outside B, and on B
//     Y_B + [R F^-1 (Y_B, 0)]_B = P_B - [R F^-1 (0, P_outside)]_B,
// a system of the band's size that is as well conditioned as the paper model's (its
// boundary-free part is the identity). F^-1 costs two tridiagonal sweeps over the image.
// Then S = F^-1 Y. A sample D does not see (unseen_samples) leaves D, and so this system,
// singular: the row of its own pixel (always in the band: D's column there is F's 3 x 3
// plus R) is replaced by the condition that the sample keep its pixel value,
// [F^-1 Y]_j = P_j, so that the rest is solved and the pixel takes what cannot be shown.
#pragma once

#include <cstddef>
#include <vector>

#include "bixels/display_model.hpp"
#include "bixels/display_operator.hpp"
#include "bixels/image.hpp"
#include "make/linear_system.hpp"

namespace bixels {

// The bilinear part F of the display at scale 1 along one axis, as a tridiagonal matrix,
// with its factorisation and that of its transpose (Thomas' algorithm: diagonally
// dominant, so no pivoting).
class BilinearStencil {
public:
    BilinearStencil(int size, RenderFilter filter);
    int size() const { return int(diag_.size()); }
    // Row u of F: sub(u) on sample u - 1, diag(u) on u, super(u) on u + 1.
    double sub(int u) const { return sub_[std::size_t(u)]; }
    double diag(int u) const { return diag_[std::size_t(u)]; }
    double super(int u) const { return super_[std::size_t(u)]; }
    // x <- F^-1 x (or F^-T x) for `count` interleaved vectors: element k of vector j at
    // data[k * stride + j]. One sweep down, one up.
    void solve(double* data, std::size_t stride, std::size_t count, bool transpose) const;

private:
    struct Factor {
        std::vector<double> sub, inv_pivot, upper;  // L U with unit-diagonal U (upper = U's super)
    };
    static Factor factor(const std::vector<double>& sub, const std::vector<double>& diag,
                         const std::vector<double>& super);
    std::vector<double> sub_, diag_, super_;
    Factor f_, ft_;
};

// Samples the display D = F + R (residue: the Paper model's operator, whose rows are R)
// does not see: every pixel's weight on them is (numerically) zero. It happens where a
// sample's only region is a sliver no supersample falls in; D is then singular, and make
// keeps such samples at their pixel values. Empty when there are none.
std::vector<bool> unseen_samples(const DisplayOperator& residue, const Image& pixels, RenderFilter filter);

class AreaSystem final : public LinearSystem {
public:
    // residue: the display operator of the model Paper, whose rows are R; unseen: the
    // samples kept at their pixel values (unseen_samples), or empty.
    AreaSystem(const DisplayOperator& residue, const Image& pixels, RenderFilter filter, int threads,
               const std::vector<bool>& unseen = {});

    std::size_t size() const override { return residue_.rows(); }
    int channels() const override { return channels_; }
    const std::vector<double>& rhs() const override { return b_; }
    std::vector<double> start() const override;  // P_B: S = F^-1 P, the boundary-free deconvolution
    void multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const override;
    void multiply_transpose(const std::vector<double>& x, std::vector<double>& y, int threads) const override;
    void samples(const std::vector<double>& x, Image& out, int threads) const override;
    void display(const float* samples, float* shown, int threads) const override;

private:
    // image <- F^-1 image (or F^-T), (H, W, C) doubles.
    void invert_bilinear(std::vector<double>& image, bool transpose, int threads) const;
    // Row i of R applied to image (H, W, C doubles) into out[0 .. C).
    template <class T>
    void residue_row(std::size_t i, const T* image, double* out) const;

    const DisplayOperator& residue_;
    const Image& p_;
    int channels_;
    BilinearStencil fx_, fy_;
    std::vector<bool> pinned_;  // per band row: its sample keeps its pixel value (row replaced)
    std::vector<double> b_;
    mutable std::vector<double> image_;  // scratch of multiply: one image of doubles
};

}  // namespace bixels
