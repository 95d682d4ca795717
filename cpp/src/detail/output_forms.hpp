// The result-returning and strip-by-strip forms of an operation that writes an output
// window (render, warp), in the manner of ImageBufAlgo: both call its write-into form,
// `fill(roi, data)`, for the whole output or for consecutive strips of rows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/output_size.hpp"
#include "bixels/render.hpp"

namespace bixels {

using FillRoi = std::function<void(const RenderRoi& roi, float* data)>;
using StripSink = std::function<void(int y0, int rows, const float* data)>;

// The whole width x height x channels output; throws bixels::Error naming `operation`
// when it is too large to hold.
inline std::vector<float> whole_output(int width, int height, int channels, const std::string& operation,
                                       const FillRoi& fill) {
    check_output_fits(width, height, channels, operation);
    std::vector<float> out(std::size_t(width) * std::size_t(height) * std::size_t(channels));
    fill(RenderRoi{0, 0, width, height}, out.data());
    return out;
}

// Consecutive strips of at most strip_rows rows, top to bottom, each handed to sink.
inline void output_in_strips(int width, int height, int channels, int strip_rows, const std::string& operation,
                             const FillRoi& fill, const StripSink& sink) {
    if (strip_rows < 1)
        throw Error(operation + " strip rows must be at least 1, got " + std::to_string(strip_rows));
    const int rows = std::min(strip_rows, height);
    std::vector<float> strip(std::size_t(rows) * std::size_t(width) * std::size_t(channels));
    for (int y0 = 0; y0 < height; y0 += rows) {
        const int n = std::min(rows, height - y0);
        fill(RenderRoi{0, y0, width, y0 + n}, strip.data());
        sink(y0, n, strip.data());
    }
}

}  // namespace bixels
