// The SVG reader on arbitrary bytes, then the rasteriser on what it reads: the path from an
// SVG file to codes (bixels.rasterize, bixels make, the plugin's bixel:boundaries) must give
// codes or throw bixels::Error, never crash, hang, run out of memory or leak another exception.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bixels/error.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The reader takes paths: each input goes through one temporary file.
    static const std::string path = [] {
        const char* dir = std::getenv("TMPDIR");
        return std::string(dir ? dir : "/tmp") + "/bixels-fuzz-" + std::to_string(getpid()) + ".svg";
    }();
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        std::abort();
    }
    try {
        bixels::rasterize(bixels::read_svg(path, 24, 16), 24, 16);
    } catch (const bixels::Error&) {
        // A clear refusal is the expected outcome for most inputs.
    }
    std::remove(path.c_str());
    return 0;
}
