// The code decoder, evaluation and display on arbitrary code bytes, sample values (NaN,
// infinities and denormals included) and points: no crash, no undefined behaviour.
#include <cmath>
#include <cstdint>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/render.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    bixels::fuzz::Input in(data, size);
    const int w = in.range(1, 12), h = in.range(1, 12), c = in.range(1, 4);
    bixels::Image img(w, h, c);
    for (std::size_t k = 0; k < img.sample_count(); ++k) img.codes()[k] = in.byte();
    for (std::size_t k = 0; k < img.sample_count() * std::size_t(c); ++k)
        img.samples()[k] = in.byte() < 200 ? float(in.byte()) / 64.0f : in.raw<float>();
    float out[4];
    for (int k = 0; k < 16 && !in.empty(); ++k) {
        const double x = in.byte() < 240 ? in.range(0, 255) / 255.0 * (w + 1) - 1 : in.raw<double>();
        const double y = in.byte() < 240 ? in.range(0, 255) / 255.0 * (h + 1) - 1 : in.raw<double>();
        bixels::evaluate(img, x, y, out);
        bixels::evaluate_bilinear(img, x, y, out);
    }
    bixels::RenderOptions opt;
    opt.scale = 0.25 + in.range(0, 31) / 4.0;
    opt.supersample = in.range(1, 5);
    opt.antialias = in.byte() & 1;
    opt.filter = in.byte() & 1 ? bixels::RenderFilter::Box : bixels::RenderFilter::Tent;
    opt.threads = 1;
    try {
        bixels::render(img, opt);
    } catch (const bixels::Error&) {
    }
    return 0;
}
