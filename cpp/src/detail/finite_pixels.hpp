// Operations that fit models to pixels refuse non-finite values, naming the first one.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "bixels/error.hpp"

namespace bixels::detail {

// Row-major width x height x channels floats; `op` names the operation in the message.
inline void check_finite_pixels(const float* pixels, std::size_t width, std::size_t height, std::size_t channels,
                                const char* op) {
    for (std::size_t i = 0; i < width * height * channels; ++i)
        if (!std::isfinite(pixels[i])) {
            const std::size_t p = i / channels;
            throw Error(std::string(op) + " needs finite pixels; the pixel at column " + std::to_string(p % width) +
                        ", row " + std::to_string(p / width) + ", channel " + std::to_string(i % channels) +
                        " holds " + std::to_string(pixels[i]));
        }
}

}  // namespace bixels::detail
