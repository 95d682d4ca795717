// Random bixel images for the C++ tests: uniform samples, every code byte equally likely.
#pragma once

#include <cstdint>
#include <random>

#include "bixels/image.hpp"

inline bixels::Image random_bixels(int w, int h, int c, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(0, 1);
    std::uniform_int_distribution<int> byte(0, 255);
    bixels::Image img(w, h, c);
    for (std::size_t k = 0; k < img.sample_count() * std::size_t(c); ++k) img.samples()[k] = value(rng);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.set_code(x, y, bixels::Code(std::uint8_t(byte(rng))));
    return img;
}
