// Test pixels: a two-colour scene area-sampled exactly enough (32 x 32 points a pixel) and
// rounded to 8 bits, shared by the detection and refinement tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace bixels::test_scenes {

// Pixels covered by {inside(x, y)}, area-sampled on 32 x 32 points a pixel, two colours.
template <class Inside>
std::vector<float> area_sampled(int w, int h, Inside inside) {
    std::vector<float> px(std::size_t(w) * h * 3);
    const int n = 32;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int count = 0;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) count += inside(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
            const double a = double(count) / (n * n);
            const float colour[3] = {float(0.2 + 0.7 * a), float(0.3 + 0.5 * a), float(0.6 - 0.3 * a)};
            for (int c = 0; c < 3; ++c) px[(std::size_t(y) * w + x) * 3 + c] = std::round(colour[c] * 255) / 255;
        }
    return px;
}

}  // namespace bixels::test_scenes
