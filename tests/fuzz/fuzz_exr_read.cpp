// The bixel EXR reader on arbitrary bytes: it must give an image or throw bixels::Error,
// never crash, hang or leak another exception. A readable small image is then evaluated
// and rendered, to reach whatever a file can put in front of the core.
#include <cstdint>
#include <cstdio>
#include <string>

#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/exr_io.hpp"
#include "bixels/render.hpp"
#include "input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = input_file(data, size, ".bxl");
    try {
        bixels::read_info(path);
        const bixels::Image img = bixels::read(path);
        if (img.sample_count() <= 64 * 64) {
            float value[64];
            if (img.channels() <= 64) bixels::evaluate(img, img.width() * 0.37, img.height() * 0.61, value);
            bixels::RenderOptions opt;
            opt.scale = 1.5;
            opt.threads = 1;
            bixels::render(img, opt);
        }
    } catch (const bixels::Error&) {
        // A clear error is the expected outcome for most inputs.
    }
    std::remove(path.c_str());
    return 0;
}
