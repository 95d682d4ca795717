// Making bixels from pixels: bixels.make, with the boundaries given as codes, as vector
// boundaries or an SVG (through bixels.rasterize), as a label map or as a soft mask (through
// codes_from_labels, codes_from_mask); and its report.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/detect.hpp"
#include "bixels/error.hpp"
#include "bixels/labels.hpp"
#include "bixels/make.hpp"
#include "report_binding.hpp"

namespace bixels::python {

MakeOptions make_options(const std::string& method, double tol, const py::object& max_iter, const std::string& filter,
                         int supersample, int threads) {
    MakeOptions opt;
    opt.method = parse_method(method);
    opt.tolerance = tol;
    if (!max_iter.is_none()) {  // None: the method's default (0)
        opt.max_iterations = max_iter.cast<int>();
        if (opt.max_iterations < 1)
            throw Error("max_iter must be at least 1, got " + std::to_string(opt.max_iterations));
    }
    opt.filter = parse_filter(filter);
    opt.supersample = supersample;
    opt.threads = threads;
    return opt;
}


namespace {

// A map (labels, mask) of shape (H * f, W * f) for the pixels' H x W: its factor f.
int map_factor(const py::object& map, int width, int height, const char* what) {
    const py::array a = as_array(map, what);
    const int factor = a.ndim() == 2 ? int(a.shape(1) / width) : 0;
    if (factor < 1 || a.shape(0) != py::ssize_t(height) * factor || a.shape(1) != py::ssize_t(width) * factor)
        throw Error(std::string(what) + " must have shape (H * f, W * f) for the pixels' (" + std::to_string(height) +
                    ", " + std::to_string(width) + ") and an integer f >= 1, got " + shape_text(a));
    return factor;
}

py::object make_bixels(const py::object& pixels_in, const py::object& codes, const py::object& boundaries,
                       const py::object& labels, const py::object& mask, bool return_report,
                       const std::string& method, double tol, const py::object& max_iter, const std::string& filter,
                       int supersample, const std::string& model, double step, int threads,
                       const py::object& progress, long long max_crossings, std::size_t max_points,
                       std::size_t max_shapes, std::optional<int> point_bits) {
    std::vector<std::string> given;
    for (const auto& [name, value] : {std::pair<const char*, const py::object*>{"codes", &codes},
                                      {"boundaries", &boundaries}, {"labels", &labels}, {"mask", &mask}})
        if (!value->is_none()) given.push_back(name);
    if (given.size() > 1) {
        std::string names;
        for (const std::string& n : given) names += (names.empty() ? "" : ", ") + n;
        throw Error("make takes at most one of codes, boundaries, labels or mask, got " + names);
    }
    const py::array pixels_array = as_array(pixels_in, "pixels");  // converted once, a list too
    if (pixels_array.ndim() != 2 && pixels_array.ndim() != 3)
        throw Error("pixels must have shape (H, W) or (H, W, C), got " + shape_text(pixels_array));
    // Codes given as they are have point bits as in BixelImage; boundaries are rasterised
    // with the rasteriser's default.
    Image pixels = image_from_arrays(pixels_array, codes, py::none(), model_name(DisplayModel::Area),
                                     given_point_bits(codes, point_bits), "make", "pixels");
    const int w = pixels.width(), h = pixels.height();
    RasterizeOptions raster_opt;
    raster_opt.threads = threads;
    raster_opt.max_crossings = max_crossings;
    if (point_bits) raster_opt.point_bits = *point_bits;
    SvgLimits svg_limits;
    svg_limits.max_points = max_points;
    svg_limits.max_shapes = max_shapes;
    std::optional<Rasterized> raster;
    if (!boundaries.is_none()) {
        if (py::isinstance<Rasterized>(boundaries)) {
            raster = boundaries.cast<Rasterized>();
            if (raster->width != w || raster->height != h)
                throw Error("boundaries are rasterised for " + std::to_string(raster->width) + " x " +
                            std::to_string(raster->height) + " samples, the pixels are " + std::to_string(w) +
                            " x " + std::to_string(h));
            if (point_bits && *point_bits != raster->codes.point_bits())
                throw Error("boundaries are rasterised with " + std::to_string(raster->codes.point_bits()) +
                            " point bits, point_bits= asks for " + std::to_string(*point_bits));
        } else if (py::isinstance<py::str>(boundaries) && boundaries.cast<std::string>() == kDetectBoundaries) {
            py::gil_scoped_release release;
            raster = rasterize_detected(pixels, raster_opt);
        } else {
            raster = rasterize_boundaries(boundaries, w, h, std::nullopt, raster_opt, svg_limits);
        }
    } else if (!labels.is_none()) {
        raster = labels_to_codes(labels, map_factor(labels, w, h, "labels"), raster_opt);
    } else if (!mask.is_none()) {
        raster = mask_to_codes(mask, map_factor(mask, w, h, "mask"), kMaskLevel, raster_opt);
    }
    if (raster) pixels.codes() = std::move(raster->codes);

    MakeOptions opt = make_options(method, tol, max_iter, filter, supersample, threads);
    opt.model = parse_model(model);
    opt.step = step;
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
    if (raster) report.raster = raster->report;
    py::object img = py::cast(std::move(out));
    return return_report ? py::object(py::make_tuple(img, std::move(report))) : img;
}

}  // namespace

void bind_make(py::module_& m) {
    ReportBinding<MakeReport>(m, "MakeReport", "What bixels.make's solver did.")
        .computed("method", [](const MakeReport& r) { return method_name(r.method); }, "\"gmres\", \"cg\" or \"paper\".")
        .field("residuals", &MakeReport::residuals,
               "max |render(S, 1) - P| over the value range of P: at S = P, then after each iteration.")
        .computed("iterations", [](const MakeReport& r) { return r.residuals.size() - 1; })
        .field("operator_applications", &MakeReport::operator_applications,
               "Products with the display operator or its transpose in the solve.")
        .field("unknowns", &MakeReport::unknowns,
               "Samples solved for, per channel: every sample under the model \"area\", those whose display "
               "reads a boundary under \"paper\".")
        .field("unseen_samples", &MakeReport::unseen_samples,
               "Under the model \"area\": samples no pixel's display weighs (their region a sliver no "
               "supersample falls in), and samples a solve short of the pixels sent far beyond them (a "
               "direction the display hardly sees), kept at their pixel values.")
        .field("seconds", &MakeReport::seconds, "Time to assemble the operator and solve.")
        .field("final_residual", &MakeReport::final_residual,
               "The residual of the returned float32 samples, relative to the value range; float32 rounding "
               "can leave it above tol when the range is small next to the values.")
        .field("converged", &MakeReport::converged,
               "True when the returned samples show the pixels to tol (or to float32 rounding). Not always "
               "possible under the model \"area\": a sample no supersample sees (unseen_samples) leaves the "
               "display singular, regions small next to the supersample spacing leave it near singular; the "
               "solve then stops once 60 iterations have not halved the residual (with max_iter None).")
        .field("raster", &MakeReport::raster,
               "The RasterReport of the boundaries, labels or mask make rasterised; None when given codes.")
        .finish();

    const MakeOptions defaults;
    py::dict make_defaults;
    make_defaults["method"] = method_name(defaults.method);
    make_defaults["tol"] = defaults.tolerance;
    make_defaults["filter"] = filter_name(defaults.filter);
    make_defaults["model"] = model_name(defaults.model);
    make_defaults["supersample"] = defaults.supersample;
    make_defaults["step"] = defaults.step;
    make_defaults["threads"] = defaults.threads;
    m.attr("DEFAULTS")["make"] = make_defaults;
    m.attr("MAKE_METHODS") = py::make_tuple(method_name(MakeMethod::Gmres), method_name(MakeMethod::ConjugateGradient),
                                            method_name(MakeMethod::Paper));

    m.def("make", &make_bixels, py::arg("pixels"), py::arg("codes") = py::none(), py::kw_only(),
          py::arg("boundaries") = py::none(), py::arg("labels") = py::none(), py::arg("mask") = py::none(),
          py::arg("return_report") = false, py::arg("method") = method_name(defaults.method),
          py::arg("tol") = defaults.tolerance, py::arg("max_iter") = py::none(),
          py::arg("filter") = filter_name(defaults.filter), py::arg("supersample") = defaults.supersample,
          py::arg("model") = model_name(defaults.model), py::arg("step") = defaults.step,
          py::arg("threads") = defaults.threads, py::arg("progress") = py::none(),
          py::arg("max_crossings") = RasterizeOptions{}.max_crossings, py::arg("max_points") = SvgLimits{}.max_points,
          py::arg("max_shapes") = SvgLimits{}.max_shapes, py::arg("point_bits") = py::none(), R"doc(
The bixel image whose display at scale 1 reproduces pixels: D(S) = P, with D the display
(render at scale 1) under the model and filter that formed the pixels, for the given
boundaries, so that render(make(P, ...)) (with the same filter) returns P to the solver's
tolerance, where that is possible (see MakeReport.converged).

pixels: (H, W) or (H, W, C) real numbers. Boundaries, at most one of (none: no boundaries):
codes, (H, W) codes (uint8 bytes for 3 point bits); boundaries, an SVG file, a list of (N, 2) polylines in
sample coordinates (both through rasterize), a Rasterized, or "detect": those
detect_boundaries finds in the pixels (with its defaults); labels, an integer label map of
shape (H * f, W * f) for an integer factor f (through codes_from_labels); mask, a soft mask
of that shape, with boundaries at its 0.5 level (through codes_from_mask).

model: "area" (the pixels are the filter's average of the bixel image, as a renderer or
camera forms them; every sample is an unknown) or "paper" (the paper's display; only samples
whose display reads a boundary are unknowns), which the image carries. filter: the filter
that formed the pixels, "box" (area sampling) or "tent". method: "gmres" (restarted GMRES,
fewest operator applications), "cg" (conjugate gradients on the normal equations) or "paper"
(the paper's S <- S - step * (D(S) - P), step in (0, 2)). tol: stop once
max |D(S) - P| <= tol * (max P - min P). max_iter: None for the method's default.
supersample, threads: as in render. max_crossings, max_points, max_shapes: the work limits
of rasterising boundaries (rasterize). point_bits: p of the codes, 3 to 7 (spec section
2a); None: 3 for codes given or none, DEFAULT_POINT_BITS for boundaries, labels and masks
(uint16 codes must say theirs). progress: called as progress(iteration, residual)
after each iteration.

Returns a BixelImage, or (BixelImage, MakeReport) with return_report=True.
)doc");
}

}  // namespace bixels::python
