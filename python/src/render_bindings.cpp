// Display and making: bixels.render, bixels.render_strips, bixels.make.
#include <cmath>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/make.hpp"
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
    py::array_t<float> out({py::ssize_t(roi.height()), py::ssize_t(roi.width()),
                            py::ssize_t(img.channels())});
    float* o = out.mutable_data();
    {
        py::gil_scoped_release release;
        render(o, img, opt, roi);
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
    py::gil_scoped_release release;
    render_strips(img, opt, strip_rows, [&](int y0, int rows, const float* data) {
        py::gil_scoped_acquire acquire;
        py::array_t<float> strip({py::ssize_t(rows), py::ssize_t(width), C});
        std::copy(data, data + strip.size(), strip.mutable_data());
        sink(y0, strip);
    });
}

MakeMethod parse_method(const std::string& name) {
    if (name == "gmres") return MakeMethod::Gmres;
    if (name == "cg") return MakeMethod::ConjugateGradient;
    if (name == "paper") return MakeMethod::Paper;
    throw Error("method must be \"gmres\", \"cg\" or \"paper\", got \"" + name + "\"");
}

py::tuple make_image(const Image& pixels, const std::string& method, double tol,
                     const py::object& max_iter, const std::string& filter, int supersample,
                     const std::string& model, double step, int threads, const py::object& progress) {
    MakeOptions opt;
    opt.model = parse_model(model);
    opt.method = parse_method(method);
    opt.tolerance = tol;
    opt.max_iterations = max_iter.is_none() ? 0 : max_iter.cast<int>();
    if (!max_iter.is_none() && opt.max_iterations < 1)
        throw Error("max_iter must be at least 1, got " + std::to_string(opt.max_iterations));
    opt.filter = parse_filter(filter);
    opt.supersample = supersample;
    opt.step = step;
    opt.threads = threads;
    if (!progress.is_none()) {
        if (!PyCallable_Check(progress.ptr())) throw Error("progress must be callable or None");
        opt.progress = [progress](int iteration, double residual) {
            py::gil_scoped_acquire acquire;
            progress(iteration, residual);
        };
    }
    Image out;
    MakeReport report;
    {
        py::gil_scoped_release release;
        make(out, pixels, opt, &report);
    }
    return py::make_tuple(std::move(out), std::move(report));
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

    py::class_<MakeReport>(m, "MakeReport", "What bixels.make's solver did.")
        .def_property_readonly("method", [](const MakeReport& r) { return method_name(r.method); },
                               "\"gmres\", \"cg\" or \"paper\".")
        .def_readonly("residuals", &MakeReport::residuals,
                      "max |render(S, 1) - P| over the value range of P: at S = P, then after "
                      "each iteration.")
        .def_property_readonly("iterations", [](const MakeReport& r) { return r.residuals.size() - 1; })
        .def_readonly("operator_applications", &MakeReport::operator_applications,
                      "Products with the display operator or its transpose in the solve.")
        .def_readonly("unknowns", &MakeReport::unknowns,
                      "Samples solved for, per channel: every sample under the model \"area\", "
                      "those whose display reads a boundary under \"paper\".")
        .def_readonly("unseen_samples", &MakeReport::unseen_samples,
                      "Under the model \"area\": samples no pixel's display weighs (their region a sliver "
                      "no supersample falls in), kept at their pixel values.")
        .def_readonly("seconds", &MakeReport::seconds, "Time to assemble the operator and solve.")
        .def_readonly("final_residual", &MakeReport::final_residual,
                      "The residual of the returned float32 samples, relative to the value range; "
                      "float32 rounding can leave it above tol when the range is small next to "
                      "the values.")
        .def_readonly("converged", &MakeReport::converged,
                      "True when the returned samples show the pixels to tol (or to float32 "
                      "rounding). Not always possible under the model \"area\": a sample no "
                      "supersample sees (unseen_samples) leaves the display singular, regions small "
                      "next to the supersample spacing leave it near singular; the solve then stops "
                      "once 60 iterations have not halved the residual (with max_iter None).")
        .def("as_dict",
             [](const MakeReport& r) {
                 py::dict d;
                 d["method"] = method_name(r.method);
                 d["residuals"] = r.residuals;
                 d["iterations"] = r.residuals.size() - 1;
                 d["operator_applications"] = r.operator_applications;
                 d["unknowns"] = r.unknowns;
                 d["unseen_samples"] = r.unseen_samples;
                 d["seconds"] = r.seconds;
                 d["final_residual"] = r.final_residual;
                 d["converged"] = r.converged;
                 return d;
             },
             "The report's fields as a dict.")
        .def("__repr__", [](const MakeReport& r) {
            return "<MakeReport " + method_name(r.method) + " iterations=" +
                   std::to_string(r.residuals.size() - 1) + " operator_applications=" +
                   std::to_string(r.operator_applications) + " final_residual=" +
                   std::to_string(r.final_residual) + " seconds=" + std::to_string(r.seconds) + ">";
        });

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

    const MakeOptions make_defaults;
    // The library's defaults, for the command line's options and help (one place: the
    // C++ options structs).
    py::dict render_defaults_dict, make_defaults_dict;
    render_defaults_dict["scale"] = defaults.scale;
    render_defaults_dict["supersample"] = defaults.supersample;
    render_defaults_dict["filter"] = filter_name(defaults.filter);
    render_defaults_dict["threads"] = defaults.threads;
    render_defaults_dict["antialias"] = defaults.antialias;
    make_defaults_dict["method"] = method_name(make_defaults.method);
    make_defaults_dict["tol"] = make_defaults.tolerance;
    make_defaults_dict["filter"] = filter_name(make_defaults.filter);
    make_defaults_dict["model"] = model_name(make_defaults.model);
    make_defaults_dict["supersample"] = make_defaults.supersample;
    make_defaults_dict["step"] = make_defaults.step;
    make_defaults_dict["threads"] = make_defaults.threads;
    py::dict all_defaults;
    all_defaults["render"] = render_defaults_dict;
    all_defaults["make"] = make_defaults_dict;
    m.attr("DEFAULTS") = all_defaults;
    // The names the options take, for the command line's choices.
    m.attr("DISPLAY_MODELS") = py::make_tuple(model_name(DisplayModel::Area), model_name(DisplayModel::Paper));
    m.attr("FILTERS") = py::make_tuple(filter_name(RenderFilter::Box), filter_name(RenderFilter::Tent));
    m.attr("MAKE_METHODS") = py::make_tuple(method_name(MakeMethod::Gmres), method_name(MakeMethod::ConjugateGradient),
                                            method_name(MakeMethod::Paper));

    m.def("make_bixels", &make_image, py::arg("pixels"), py::arg("method") = method_name(make_defaults.method),
          py::arg("tol") = make_defaults.tolerance, py::arg("max_iter") = py::none(),
          py::arg("filter") = filter_name(make_defaults.filter), py::arg("supersample") = make_defaults.supersample,
          py::arg("model") = model_name(make_defaults.model), py::arg("step") = make_defaults.step,
          py::arg("threads") = make_defaults.threads, py::arg("progress") = py::none(), R"doc(
The solver behind bixels.make: pixels is a BixelImage holding the pixels P as samples and
the boundaries as codes. Returns (BixelImage, MakeReport); the image carries the model.
)doc");
}

}  // namespace bixels::python
