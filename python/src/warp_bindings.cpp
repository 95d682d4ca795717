// bixels._core: warp to pixels (bixels.warp's pixel output).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/warp.hpp"

namespace bixels::python {

namespace {

// None (clamp to edge), one number for every channel, or one per channel.
std::vector<float> parse_background(const py::object& background, int channels) {
    if (background.is_none()) return {};
    py::array a = as_array(background, "background");
    require_kind(a, "fiub", "background", "numbers");
    auto values = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    if (a.ndim() == 0) return std::vector<float>(std::size_t(channels), values.data()[0]);
    if (a.ndim() != 1)
        throw Error("background must be a number or one value per channel, got shape " + shape_text(a));
    return std::vector<float>(values.data(), values.data() + values.size());
}

py::array_t<float> warp_pixels(const Image& img, const py::object& transform, double scale,
                               const py::object& size, int supersample, bool antialias,
                               const std::string& filter, const py::object& model,
                               const py::object& background, int threads) {
    const Transform t = to_transform(transform);
    WarpOptions opt;
    opt.display = render_options(scale, supersample, antialias, threads, filter, model);
    if (!size.is_none()) {
        parse_size(size, "warp", opt.width, opt.height);
    } else if (t.field_width) {
        opt.width = t.field_width;
        opt.height = t.field_height;
    } else {
        opt.width = img.width();
        opt.height = img.height();
    }
    opt.background = parse_background(background, img.channels());
    int width, height;
    warp_size(opt, width, height);  // before allocating the output
    const std::string output_text = "warp output " + std::to_string(width) + " x " +
                                    std::to_string(height) + " x " + std::to_string(img.channels());
    if (double(width) * double(height) * img.channels() > double(std::numeric_limits<py::ssize_t>::max() / 8))
        throw Error(output_text + " is too large to hold");
    py::array_t<float> out;
    try {
        out = py::array_t<float>({py::ssize_t(height), py::ssize_t(width), py::ssize_t(img.channels())});
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_MemoryError)) throw;
        throw Error(output_text + " floats cannot be allocated");
    }
    float* o = out.mutable_data();
    {
        // A callable map takes the GIL back for each batch, on this thread.
        py::gil_scoped_release release;
        warp(img, *t.inverse, opt, RenderRoi{0, 0, width, height}, o);
    }
    return out;
}

}  // namespace

void bind_warp(py::module_& m) {
    const RenderOptions defaults;
    m.def("warp_pixels", &warp_pixels, py::arg("img"), py::arg("transform"), py::arg("scale") = defaults.scale,
          py::arg("size") = py::none(), py::arg("supersample") = defaults.supersample,
          py::arg("antialias") = defaults.antialias, py::arg("filter") = filter_name(defaults.filter),
          py::arg("model") = py::none(), py::arg("background") = py::none(), py::arg("threads") = defaults.threads,
          R"doc(
The pixel output of bixels.warp: img moved by `transform` (a (2, 3) affine matrix source ->
destination, a callable inverse map f(x, y) -> (xs, ys), or an (H, W, 2) displacement field)
onto a destination of `size` = (width, height) samples, displayed at `scale` as render
displays. Returns float32 (round(height * scale), round(width * scale), C). Default size:
the field's for a displacement field, else the image's. background=None clamps source points
to the edge; a number or one value per channel shows it outside the image, anti-aliased.
)doc");
}

}  // namespace bixels::python
