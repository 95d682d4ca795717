// The SVG reader on arbitrary bytes, then the rasteriser on what it reads: the path from an
// SVG file to codes (bixels.rasterize, bixels make, the plugin's bixel:boundaries) must give
// codes or throw bixels::Error, never crash, hang, run out of memory or leak another exception.
#include <cstdint>
#include <cstdio>
#include <string>

#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"
#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = input_file(data, size, ".svg");
    try {
        bixels::rasterize(bixels::read_svg(path, 24, 16), 24, 16);
    } catch (const bixels::Error&) {
        // A clear refusal is the expected outcome for most inputs.
    }
    std::remove(path.c_str());
    return 0;
}
