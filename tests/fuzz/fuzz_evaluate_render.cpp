// The code decoder, evaluation and display on arbitrary codes of every point-bit count,
// sample values (NaN, infinities and denormals included) and points: no crash, no undefined
// behaviour.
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
    const int p = in.range(bixels::Code::kMinPointBits, bixels::Code::kMaxPointBits);
    bixels::Image img(w, h, c, p);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const unsigned value = p == bixels::Code::kPaperPointBits ? in.byte() : unsigned(in.raw<std::uint16_t>());
            img.set_code(x, y, bixels::Code(std::uint16_t(value % bixels::Code::value_limit(p)), p));
        }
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
