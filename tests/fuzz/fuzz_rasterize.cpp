// Rasterising arbitrary polylines (NaN, huge and repeated coordinates included), then
// extracting the boundary graph and rasterising it again: no crash, no undefined behaviour.
#include <cstdint>
#include <vector>

#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    bixels::fuzz::Input in(data, size);
    const int w = in.range(2, 24), h = in.range(2, 24);
    std::vector<bixels::Polyline> lines(std::size_t(in.range(0, 6)));
    for (auto& line : lines) {
        const int n = in.range(1, 24);
        for (int k = 0; k < n; ++k) {
            bixels::Point p;
            if (in.byte() < 245) {  // mostly on and around the canvas, on a fine grid
                p.x = in.range(0, 255) / 255.0 * (w + 3) - 2 + in.byte() / 65536.0;
                p.y = in.range(0, 255) / 255.0 * (h + 3) - 2 + in.byte() / 65536.0;
            } else {
                p.x = in.raw<double>();
                p.y = in.raw<double>();
            }
            line.push_back(p);
        }
        if (in.byte() & 1) line.push_back(line.front());  // closed
    }
    bixels::RasterizeOptions options;
    options.point_bits = in.range(bixels::Code::kMinPointBits, bixels::Code::kMaxPointBits);
    try {
        const bixels::Rasterized r = bixels::rasterize(lines, w, h, options);
        bixels::Image img(w, h, 1, std::vector<float>(std::size_t(w) * h, 0.0f), r.codes);
        bixels::rasterize(bixels::chain_polylines(bixels::boundary_graph(img)), w, h, options);
    } catch (const bixels::Error&) {
    }
    return 0;
}
