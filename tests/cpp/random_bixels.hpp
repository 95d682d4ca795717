// Random bixel images for the C++ tests: uniform samples, every code value of p point bits
// (spec section 2a) equally likely; p = 3, the paper's byte, unless told.
#pragma once

#include <cstdint>
#include <random>

#include "bixels/image.hpp"

inline bixels::Image random_bixels(int w, int h, int c, unsigned seed, int p = bixels::Code::kPaperPointBits) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(0, 1);
    std::uniform_int_distribution<int> code(0, int(bixels::Code::value_limit(p)) - 1);  // 0-255 for p = 3
    bixels::Image img(w, h, c, p);
    for (std::size_t k = 0; k < img.sample_count() * std::size_t(c); ++k) img.samples()[k] = value(rng);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.set_code(x, y, bixels::Code(std::uint16_t(code(rng)), p));
    return img;
}
