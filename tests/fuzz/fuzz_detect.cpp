// Detecting boundaries in arbitrary pixels (NaN, infinities and huge values included, and
// structured two-colour images most of the time), then rasterising what was found: no
// crash, no undefined behaviour, and polylines the rasteriser takes.
#include <cstdint>
#include <vector>

#include "bixels/detect.hpp"
#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    bixels::fuzz::Input in(data, size);
    const int w = in.range(1, 24), h = in.range(1, 24), c = in.range(1, 4);
    std::vector<float> pixels(std::size_t(w) * h * c);
    const float a = in.byte() / 255.0f, b = in.byte() / 255.0f;
    for (std::size_t k = 0; k < pixels.size(); k += std::size_t(c)) {
        const std::uint8_t kind = in.byte();
        for (int ch = 0; ch < c; ++ch) {
            if (kind < 240) {  // a mixture of two colours: an edge image
                const float t = kind / 239.0f;
                pixels[k + std::size_t(ch)] = (1 - t) * a * (ch + 1) / c + t * b;
            } else {
                pixels[k + std::size_t(ch)] = in.raw<float>();
            }
        }
    }
    bixels::DetectOptions options;
    options.contrast = 0.01 + in.byte() / 255.0;
    options.min_length = in.byte() / 32.0;
    options.min_region = in.range(1, 12);
    options.threads = in.range(1, 2);
    try {
        const bixels::Detected found = bixels::detect_boundaries(pixels.data(), w, h, c, options);
        if (w >= 2 && h >= 2) bixels::rasterize(found.polylines, w, h);
    } catch (const bixels::Error&) {
    }
    return 0;
}
