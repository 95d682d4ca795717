// Display and making: bixels.render, bixels.render_strips, bixels.make.
#include <cmath>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/make.hpp"
#include "bixels/render.hpp"

namespace bixels::python {

RenderFilter parse_filter(const std::string& name) {
    if (name == "tent") return RenderFilter::Tent;
    if (name == "box") return RenderFilter::Box;
    throw Error("filter must be \"tent\" or \"box\", got \"" + name + "\"");
}

RenderOptions render_options(double scale, int supersample, bool antialias, int threads,
                             const std::string& filter) {
    RenderOptions opt;
    opt.scale = scale;
    opt.supersample = supersample;
    opt.antialias = antialias;
    opt.threads = threads;
    opt.filter = parse_filter(filter);
    return opt;
}

namespace {

py::array_t<float> render_image(const Image& img, double scale, int supersample, bool antialias,
                                int threads, const std::string& filter, const py::object& roi_in) {
    const RenderOptions opt = render_options(scale, supersample, antialias, threads, filter);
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
        render(img, opt, roi, o);
    }
    return out;
}

void render_image_strips(const Image& img, const py::function& sink, int strip_rows, double scale,
                         int supersample, bool antialias, int threads, const std::string& filter) {
    const RenderOptions opt = render_options(scale, supersample, antialias, threads, filter);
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

PixelModel parse_model(const std::string& name) {
    if (name == "display") return PixelModel::Display;
    if (name == "area") return PixelModel::Area;
    throw Error("model must be \"display\" or \"area\", got \"" + name + "\"");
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
        report = make(out, pixels, opt);
    }
    return py::make_tuple(std::move(out), std::move(report));
}

}  // namespace

void bind_render(py::module_& m) {
    m.def("render", &render_image, py::arg("img"), py::arg("scale") = 1.0,
          py::arg("supersample") = 4, py::arg("antialias") = true, py::arg("threads") = 0,
          py::arg("filter") = "tent", py::arg("roi") = py::none(), R"doc(
Display a bixel image as pixels at any scale > 0 (spec section 6).

Returns float32 (H', W', C) with W' = round(W * scale), H' = round(H * scale); output pixel
(u, v) has its centre at sample coordinate ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5).
The value is the boundary-free bilinear image at the centre plus the residue (with
boundaries minus bilinear) taken at supersample x supersample points per output pixel and
filtered by `filter`: "tent" (one output pixel radius) or "box" (the pixel's footprint).
antialias=False point-samples the bixel image at the pixel centres instead (sharp, aliased).
roi=(x0, y0, x1, y1) renders only output pixels [x0, x1) x [y0, y1), exactly as the
corresponding crop of the whole render. threads: 0 = all cores.
)doc");
    m.def("render_strips", &render_image_strips, py::arg("img"), py::arg("sink"),
          py::arg("strip_rows") = 256, py::arg("scale") = 1.0, py::arg("supersample") = 4,
          py::arg("antialias") = true, py::arg("threads") = 0, py::arg("filter") = "tent", R"doc(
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
                      "Samples whose display reads a boundary: the solve's unknowns per channel.")
        .def_readonly("seconds", &MakeReport::seconds, "Time to assemble the operator and solve.")
        .def_readonly("final_residual", &MakeReport::final_residual,
                      "The residual of the returned float32 samples, relative to the value range; "
                      "float32 rounding can leave it above tol when the range is small next to "
                      "the values.")
        .def_readonly("converged", &MakeReport::converged,
                      "True when the solve reached tol within max_iter.")
        .def("__repr__", [](const MakeReport& r) {
            return "<MakeReport " + method_name(r.method) + " iterations=" +
                   std::to_string(r.residuals.size() - 1) + " operator_applications=" +
                   std::to_string(r.operator_applications) + " final_residual=" +
                   std::to_string(r.final_residual) + " seconds=" + std::to_string(r.seconds) + ">";
        });

    m.def("make_bixels", &make_image, py::arg("pixels"), py::arg("method") = "gmres",
          py::arg("tol") = 1e-6, py::arg("max_iter") = py::none(), py::arg("filter") = "tent",
          py::arg("supersample") = 4, py::arg("model") = "display", py::arg("step") = 1.0,
          py::arg("threads") = 0, py::arg("progress") = py::none(), R"doc(
The solver behind bixels.make: pixels is a BixelImage holding the pixels P as samples and
the boundaries as codes. Returns (BixelImage, MakeReport).
)doc");
}

}  // namespace bixels::python
