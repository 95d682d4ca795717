// Refining boundaries against the pixels: bixels.refine (a bixel image made again with its
// boundaries moved) and bixels.refine_boundaries (polylines), and their report.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/display_model.hpp"
#include "bixels/error.hpp"
#include "bixels/refine.hpp"
#include "report_binding.hpp"

namespace bixels::python {

namespace {

Image pixels_image(const py::object& pixels_in, const char* op) {
    const py::array a = as_array(pixels_in, "pixels");
    if (a.ndim() != 2 && a.ndim() != 3)
        throw Error(std::string(op) + ": pixels must have shape (H, W) or (H, W, C), got " + shape_text(a));
    return image_from_arrays(a, py::none(), py::none(), model_name(DisplayModel::Area), Code::kPaperPointBits, op,
                             "pixels");
}

RefineOptions refine_options(double max_shift, int iterations, int threads) {
    RefineOptions opt;
    opt.max_shift = max_shift;
    opt.iterations = iterations;
    opt.threads = threads;
    return opt;
}

// Appended to both docstrings.
const std::string kOptionsDoc = R"doc(max_shift: no boundary point moves farther, in samples; iterations: sweeps
over the points at most (they stop once the misfit no longer falls); threads: 0 for all
cores.)doc";
// The docstrings, kept alive for the module's lifetime.
std::string kBoundariesDoc, kImageDoc;

}  // namespace

void bind_refine(py::module_& m) {
    ReportBinding<RefineReport>(m, "RefineReport", "What bixels.refine and refine_boundaries did.")
        .field("error_before", &RefineReport::error_before,
               "The pooled misfit of the local two-colour area fits at the given boundaries (a root mean "
               "square of the Huber loss, in pixel value units).")
        .field("error_after", &RefineReport::error_after, "The same at the refined boundaries; never above error_before.")
        .field("noise", &RefineReport::noise, "The pixels' estimated noise deviation, which scales the robust loss.")
        .field("points", &RefineReport::points, "Boundary points near the image, fitted or moved with their neighbours.")
        .field("moved", &RefineReport::moved, "Points that moved.")
        .field("mean_shift", &RefineReport::mean_shift, "Mean distance the points moved, in samples.")
        .field("largest_shift", &RefineReport::largest_shift, "Largest distance a point moved.")
        .field("sweeps", &RefineReport::sweeps, "Sweeps that lowered the misfit and were kept.")
        .field("make", &RefineReport::make, "refine's MakeReport (with the refined boundaries' RasterReport); "
                                             "None from refine_boundaries.")
        .field("kept", &RefineReport::kept,
               "refine: False when make could not solve the samples of the refined boundaries (make.converged) "
               "and they showed the pixels at scale 1 worse than the image's own; the image is then returned "
               "as it was.")
        .finish();

    const RefineOptions defaults;
    const MakeOptions make_defaults;
    py::dict refine_defaults;
    refine_defaults["max_shift"] = defaults.max_shift;
    refine_defaults["iterations"] = defaults.iterations;
    m.attr("DEFAULTS")["refine"] = refine_defaults;

    m.def(
        "refine_boundaries",
        [](const py::iterable& boundaries, const py::object& pixels_in, double max_shift, int iterations, int threads,
           bool return_report) -> py::object {
            const std::vector<Polyline> lines = polylines_from(boundaries, "refine_boundaries");
            const Image pixels = pixels_image(pixels_in, "refine_boundaries");
            RefineReport report;
            std::vector<Polyline> refined;
            {
                py::gil_scoped_release release;
                refine_boundaries(refined, lines, pixels.samples(), pixels.width(), pixels.height(), pixels.channels(),
                                  refine_options(max_shift, iterations, threads), &report);
            }
            py::list out = polylines_to_arrays(refined);
            return return_report ? py::object(py::make_tuple(out, report)) : py::object(out);
        },
        py::arg("boundaries"), py::arg("pixels"), py::kw_only(), py::arg("max_shift") = defaults.max_shift,
        py::arg("iterations") = defaults.iterations, py::arg("threads") = defaults.threads,
        py::arg("return_report") = false,
        (kBoundariesDoc = std::string(R"doc(
Boundaries (a list of (N, 2) polylines in sample coordinates) moved to where the
area-sampled pixels (H, W) or (H, W, C) put them: near each boundary point the pixels are
fitted as area averages of two flat colours on either side of the local boundary, under a
robust loss, and the point moves along the boundary's normal to the best fit; junctions and
ends follow their arms. The polylines come back with about a sample between points near the
image (corners kept) and split at junctions (where one ends on another's vertex, or several
share one), so every junction ends its arms.
Returns float64 (N, 2) polylines, or (polylines, RefineReport) with return_report=True.
)doc") + kOptionsDoc)
            .c_str());

    m.def(
        "refine",
        [](const Image& img, const py::object& pixels_in, double max_shift, int iterations, int threads,
           const std::string& method, double tol, const py::object& max_iter, const std::string& filter,
           int supersample, bool return_report) -> py::object {
            const Image pixels = pixels_image(pixels_in, "refine");
            const MakeOptions make_opt = make_options(method, tol, max_iter, filter, supersample, threads);
            RefineReport report;
            Image out;
            const ImageRead read(img, "refine");
            {
                py::gil_scoped_release release;
                refine(out, read.image(), pixels, refine_options(max_shift, iterations, threads), make_opt, &report);
            }
            py::object result = py::cast(std::move(out));
            return return_report ? py::object(py::make_tuple(result, report)) : result;
        },
        py::arg("img"), py::arg("pixels"), py::kw_only(), py::arg("max_shift") = defaults.max_shift,
        py::arg("iterations") = defaults.iterations, py::arg("threads") = defaults.threads,
        py::arg("method") = method_name(make_defaults.method), py::arg("tol") = make_defaults.tolerance,
        py::arg("max_iter") = py::none(), py::arg("filter") = filter_name(make_defaults.filter), py::arg("supersample") = make_defaults.supersample,
        py::arg("return_report") = false,
        (kImageDoc = std::string(R"doc(
The bixel image made again from pixels (those it was made from, (H, W) or (H, W, C)) with
its boundaries refined: its boundary graph moved by refine_boundaries, rasterised with its
point bits (so boundaries may cross other tiles than before), and the samples solved with
make under its display model. For fixed boundaries make reproduces the pixels exactly, so
what refinement lowers is the misfit of the piecewise-flat scene the boundaries imply
(RefineReport.error_before, error_after). method, tol, max_iter, filter, supersample: as in
make.
Returns a BixelImage, or (BixelImage, RefineReport) with return_report=True.
)doc") + kOptionsDoc)
            .c_str());
}

}  // namespace bixels::python
