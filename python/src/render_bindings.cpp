// Display: bixels.render, bixels.render_strips, and the size rule they share.
#include <cmath>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/output_size.hpp"
#include "bixels/render.hpp"

namespace bixels::python {

RenderOptions render_options(double scale, int supersample, bool antialias, int threads,
                             const std::string& filter, const py::object& model) {
    RenderOptions opt;
    opt.scale = scale;
    opt.supersample = supersample;
    opt.antialias = antialias;
    opt.threads = threads;
    opt.filter = parse_filter(filter);
    if (!model.is_none()) opt.model = parse_model(model.cast<std::string>());
    return opt;
}

namespace {

py::array_t<float> render_image(const Image& img, double scale, int supersample, bool antialias,
                                int threads, const std::string& filter, const py::object& model,
                                const py::object& roi_in) {
    const RenderOptions opt = render_options(scale, supersample, antialias, threads, filter, model);
    int width, height;
    render_size(img, opt.scale, width, height);
    RenderRoi roi{0, 0, width, height};
    if (!roi_in.is_none()) {
        std::vector<int> r;
        try {
            r = roi_in.cast<std::vector<int>>();
        } catch (const py::cast_error&) {
            throw Error("roi must be (x0, y0, x1, y1) integers, got " + std::string(py::repr(roi_in)));
        }
        if (r.size() != 4)
            throw Error("roi must be (x0, y0, x1, y1), got " + std::to_string(r.size()) + " values");
        roi = RenderRoi{r[0], r[1], r[2], r[3]};
    }
    check_render_roi(img, opt.scale, roi);  // before allocating the output
    py::array_t<float> out = output_pixels(roi.width(), roi.height(), img.channels(), "render");
    float* o = out.mutable_data();
    const ImageRead read(img, "render");
    {
        py::gil_scoped_release release;
        render(o, read.image(), opt, roi);
    }
    return out;
}

void render_image_strips(const Image& img, const py::function& sink, int strip_rows, double scale,
                         int supersample, bool antialias, int threads, const std::string& filter,
                         const py::object& model) {
    const RenderOptions opt = render_options(scale, supersample, antialias, threads, filter, model);
    int width, height;
    render_size(img, opt.scale, width, height);
    const py::ssize_t C = img.channels();
    const ImageRead read(img, "render_strips");  // the sink runs Python, which may change img
    py::gil_scoped_release release;
    render_strips(read.image(), opt, strip_rows, [&](int y0, int rows, const float* data) {
        py::gil_scoped_acquire acquire;
        py::array_t<float> strip({py::ssize_t(rows), py::ssize_t(width), C});
        std::copy(data, data + strip.size(), strip.mutable_data());
        sink(y0, strip);
    });
}

}  // namespace

void bind_render(py::module_& m) {
    const RenderOptions defaults;
    m.def("render", &render_image, py::arg("img"), py::arg("scale") = defaults.scale,
          py::arg("supersample") = defaults.supersample, py::arg("antialias") = defaults.antialias,
          py::arg("threads") = defaults.threads, py::arg("filter") = filter_name(defaults.filter),
          py::arg("model") = py::none(), py::arg("roi") = py::none(), R"doc(
Display a bixel image as pixels at any scale > 0 (spec section 6).

Returns float32 (H', W', C) with W' = round(W * scale), H' = round(H * scale); output pixel
(u, v) has its centre at sample coordinate ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5).
model: None (the image's own, img.model), "area" or "paper". Under "area" each output pixel
is the bixel image filtered over the pixel's footprint: the boundary-free bilinear part
exactly, the residue (with boundaries minus bilinear) from supersample x supersample points
where the footprint meets a boundary tile. Under "paper" (the paper's display) the bilinear
part is taken at the pixel centre. filter: "box" (the pixel's footprint: area sampling) or
"tent" (one output pixel radius). antialias=False point-samples the bixel image at the
pixel centres instead (sharp, aliased). roi=(x0, y0, x1, y1) renders only output pixels
[x0, x1) x [y0, y1), exactly as the corresponding crop of the whole render. threads: 0 =
all cores.
)doc");
    m.def("render_strips", &render_image_strips, py::arg("img"), py::arg("sink"),
          py::arg("strip_rows") = 256, py::arg("scale") = defaults.scale,
          py::arg("supersample") = defaults.supersample, py::arg("antialias") = defaults.antialias,
          py::arg("threads") = defaults.threads, py::arg("filter") = filter_name(defaults.filter),
          py::arg("model") = py::none(), R"doc(
Render strip by strip, for outputs too large to hold: calls sink(y0, strip) for consecutive
float32 strips (rows, W', C) of at most strip_rows output rows, top to bottom. The strips
put together equal render(img, ...) with the same options.
)doc");

    m.def("scaled_size", [](int size, double scale) { return scaled_size(size, scale, "scale"); },
          py::arg("size"), py::arg("scale"),
          "round(size * scale), halves up: the one size rule of render, warp and resize.");
    m.def(
        "render_size",
        [](const Image& img, double scale) {
            int width, height;
            render_size(img, scale, width, height);
            return py::make_tuple(width, height);
        },
        py::arg("img"), py::arg("scale"),
        "(width, height) of render(img, scale): round(W * scale) x round(H * scale), halves up.");

    m.def("check_fits_in_memory", &check_fits_in_memory, py::arg("bytes"), py::arg("what"),
          "Raises BixelsError when bytes for what exceed this machine's memory (or the process's limit).");
    m.def("check_fits_on_disk", &check_fits_on_disk, py::arg("path"), py::arg("bytes"), py::arg("what"),
          "Raises BixelsFileError when the file system of path has fewer than bytes free for what.");

    // The library's defaults, for the command line's options and help (one place: the
    // C++ options structs); make adds its own.
    py::dict render_defaults_dict;
    render_defaults_dict["scale"] = defaults.scale;
    render_defaults_dict["supersample"] = defaults.supersample;
    render_defaults_dict["filter"] = filter_name(defaults.filter);
    render_defaults_dict["threads"] = defaults.threads;
    render_defaults_dict["antialias"] = defaults.antialias;
    py::dict all_defaults;
    all_defaults["render"] = render_defaults_dict;
    m.attr("DEFAULTS") = all_defaults;
    // The names the options take, for the command line's choices.
    m.attr("DISPLAY_MODELS") = py::make_tuple(model_name(DisplayModel::Area), model_name(DisplayModel::Paper));
    m.attr("FILTERS") = py::make_tuple(filter_name(RenderFilter::Box), filter_name(RenderFilter::Tent));
}

}  // namespace bixels::python
