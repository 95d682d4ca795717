// The display operator D of a bixel image (spec section 7): render at scale 1, as a linear
// map of the samples for fixed codes, D = F + R. F is the bilinear part: under the model
// Paper the identity, under Area the filter's exact average of the bilinear interpolant, a
// 3 x 3 stencil. R is the filtered residue; its row for pixel p is non-zero only where
// p's filter footprint touches a boundary tile, and reads samples within two of p.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/display_model.hpp"
#include "bixels/image.hpp"
#include "bixels/render.hpp"

namespace bixels {

class DisplayOperator {
public:
    // Assembles the operator for the codes of `img` (its samples are not read) with
    // render's filter, supersampling and model at scale 1. Its rows are kept as D - I.
    DisplayOperator(const Image& img, RenderFilter filter, int supersample, int threads, DisplayModel model);

    int width() const { return width_; }
    int height() const { return height_; }

    // The rows of D - I that are not zero, as a sparse matrix over pixel indices y * W + x:
    // row i is pixel row_pixel(i), with entries [row_start(i), row_start(i + 1)).
    std::size_t rows() const { return pixels_.size(); }
    std::uint32_t row_pixel(std::size_t i) const { return pixels_[i]; }
    std::size_t row_start(std::size_t i) const { return starts_[i]; }
    std::uint32_t column(std::size_t e) const { return columns_[e]; }
    double weight(std::size_t e) const { return weights_[e]; }

    // out = D(in) for row-major (H, W, channels) images; in and out must not overlap.
    void apply(const float* in, int channels, float* out) const;

private:
    int width_ = 0, height_ = 0;
    std::vector<std::uint32_t> pixels_;
    std::vector<std::size_t> starts_{0};
    std::vector<std::uint32_t> columns_;
    std::vector<double> weights_;
};

}  // namespace bixels
