// Refining arbitrary boundaries (points anywhere, loops, shared ends, runs of coincident
// points) against arbitrary pixels (structured two-colour images most of the time, raw
// floats, NaN included, otherwise), then rasterising the result: no crash, no undefined
// behaviour, the misfit never raised, and polylines the rasteriser takes.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/refine.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    bixels::fuzz::Input in(data, size);
    const int w = in.range(1, 20), h = in.range(1, 20), c = in.range(1, 4);
    std::vector<float> pixels(std::size_t(w) * h * c);
    const float a = in.byte() / 255.0f, b = in.byte() / 255.0f;
    for (std::size_t k = 0; k < pixels.size(); k += std::size_t(c)) {
        const std::uint8_t kind = in.byte();
        for (int ch = 0; ch < c; ++ch)
            pixels[k + std::size_t(ch)] = kind < 250 ? (1 - kind / 249.0f) * a * (ch + 1) / c + kind / 249.0f * b
                                                     : in.raw<float>();
    }
    std::vector<bixels::Polyline> lines(std::size_t(in.range(0, 4)));
    bixels::Point shared{in.byte() / 10.0, in.byte() / 10.0};  // an end several polylines may share
    for (bixels::Polyline& line : lines) {
        const int n = in.range(1, 12);
        for (int k = 0; k < n; ++k) {
            const std::uint8_t kind = in.byte();
            if (kind < 8) line.push_back(shared);
            else if (kind < 16 && !line.empty()) line.push_back(line.back());
            else if (kind < 20) line.push_back(bixels::Point{in.raw<double>(), in.raw<double>()});
            else line.push_back(bixels::Point{in.byte() / 10.0 - 2, in.byte() / 10.0 - 2});
        }
        if (in.byte() < 64 && !line.empty()) line.push_back(line.front());  // a loop
    }
    bixels::RefineOptions options;
    options.max_shift = in.byte() / 50.0;
    options.iterations = in.range(0, 3);
    options.threads = in.range(1, 2);
    try {
        bixels::RefineReport report;
        const std::vector<bixels::Polyline> refined =
            bixels::refine_boundaries(lines, pixels.data(), w, h, c, options, &report);
        if (report.error_after > report.error_before) std::abort();
        if (w >= 2 && h >= 2) bixels::rasterize(refined, w, h);
    } catch (const bixels::Error&) {
    }
    return 0;
}
