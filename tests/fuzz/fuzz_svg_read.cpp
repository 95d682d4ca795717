// The SVG reader on arbitrary bytes, then the rasteriser on what it reads: the path from an
// SVG file to codes (bixels.rasterize, bixels make, the plugin's bixel:boundaries) must give
// codes or throw bixels::Error, never crash, hang, run out of memory or leak another exception.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"
#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = input_file(data, size, ".svg");
    // Limits a twentieth of the defaults: a drawing at the default limits takes 0.5 s to
    // read, 20 s under the sanitisers, past the run's 10 s timeout. Reaching a limit is
    // what matters here, and these reach it in the same code.
    bixels::SvgLimits limits;
    limits.max_points /= 20;
    limits.max_shapes /= 20;
    bixels::RasterizeOptions options;
    options.max_crossings /= 20;
    try {
        bixels::rasterize(bixels::read_svg(path, 24, 16, std::nullopt, limits), 24, 16, options);
    } catch (const bixels::Error&) {
        // A clear refusal is the expected outcome for most inputs.
    }
    std::remove(path.c_str());
    return 0;
}
