// Boundaries from plain pixels: bixels.detect_boundaries.
#include "bindings.hpp"
#include "bixels/detect.hpp"
#include "bixels/display_model.hpp"
#include "bixels/error.hpp"

namespace bixels::python {

void bind_detect(py::module_& m) {
    const DetectOptions defaults;
    m.def(
        "detect_boundaries",
        [](const py::object& pixels_in, double contrast, double min_length, int min_region, int threads,
           bool return_report) -> py::object {
            const py::array pixels_array = as_array(pixels_in, "pixels");
            if (pixels_array.ndim() != 2 && pixels_array.ndim() != 3)
                throw Error("pixels must have shape (H, W) or (H, W, C), got " + shape_text(pixels_array));
            const Image pixels = image_from_arrays(pixels_array, py::none(), py::none(), model_name(DisplayModel::Area),
                                                   Code::kPaperPointBits, "detect_boundaries", "pixels");
            DetectOptions opt;
            opt.contrast = contrast;
            opt.min_length = min_length;
            opt.min_region = min_region;
            opt.threads = threads;
            Detected found;
            {
                py::gil_scoped_release release;
                detect_boundaries(found, pixels.samples(), pixels.width(), pixels.height(), pixels.channels(), opt);
            }
            py::list lines = polylines_to_arrays(found.polylines);
            if (!return_report) return std::move(lines);
            py::dict report;
            report["noise"] = found.report.noise;
            report["regions"] = found.report.regions;
            report["edge_pixels"] = found.report.edge_pixels;
            report["polylines"] = found.report.polylines;
            report["junctions"] = found.report.junctions;
            return py::make_tuple(lines, report);
        },
        py::arg("pixels"), py::kw_only(), py::arg("contrast") = defaults.contrast,
        py::arg("min_length") = defaults.min_length, py::arg("min_region") = defaults.min_region,
        py::arg("threads") = defaults.threads, py::arg("return_report") = false, R"doc(
Sub-pixel boundaries of area-sampled pixels (H, W) or (H, W, C) (values 0-1, as read_pixels
gives them), as a list of float64 (N, 2) polylines of (x, y) sample coordinates (pixel (x, y)
centred on (x, y)), junctions shared, which rasterize and make accept. Regions are found
first (pixels whose 3 x 3 block is a plane within the noise, joined); each pixel between two
regions is unmixed into the fraction it holds of one against the other, and carries the
straight boundary that covers exactly that fraction, with the normal fitting its 3 x 3 block
best (piecewise-linear interface reconstruction). contrast: the least colour step (largest
over the channels) between two regions for a boundary; min_length: shorter polylines are
dropped; min_region: the fewest smooth pixels a region needs. return_report=True also
returns a dict: noise (estimated standard deviation), regions, edge_pixels, polylines,
junctions.
)doc");
    py::dict detect_defaults;
    detect_defaults["contrast"] = defaults.contrast;
    detect_defaults["min_length"] = defaults.min_length;
    detect_defaults["min_region"] = defaults.min_region;
    m.attr("DEFAULTS")["detect"] = detect_defaults;
    m.attr("DETECT_BOUNDARIES") = kDetectBoundaries;
}

}  // namespace bixels::python
