// Boundaries in and out: polylines and label maps to codes, and an image's boundary graph
// back to polylines.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "report_binding.hpp"
#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/labels.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"

namespace bixels::python {

std::vector<Polyline> polylines_from(const py::iterable& items, const char* op) {
    if (py::isinstance<py::array>(items))
        throw Error("boundaries must be a list of (N, 2) arrays, not one array");
    std::vector<Polyline> out;
    std::size_t index = 0;
    for (const py::handle& item : items) {
        const std::string what = "boundary polyline " + std::to_string(index);
        py::array raw = as_array(item, what);
        require_kind(raw, "fiu", what, "real numbers");
        if (raw.ndim() != 2 || raw.shape(1) != 2)
            throw Error("boundary polyline " + std::to_string(index) + " must have shape (N, 2), got " + shape_text(raw));
        const auto a = converted<double>(raw, op, what);
        const double* d = a.data();
        try {
            Polyline line(std::size_t(a.shape(0)));
            for (std::size_t k = 0; k < line.size(); ++k) line[k] = {d[2 * k], d[2 * k + 1]};
            out.push_back(std::move(line));
        } catch (const std::bad_alloc&) {
            throw OutOfMemory(std::string(op) + ": not enough memory to copy " + what + " (" +
                              std::to_string(a.shape(0)) + " points, " +
                              bytes_text(double(a.shape(0)) * sizeof(Point)) + ")");
        }
        ++index;
    }
    return out;
}

namespace {

py::array map_array(const py::object& obj, const char* what) {
    py::array a = as_array(obj, what);
    if (a.ndim() != 2) throw Error(std::string(what) + " must be a 2-D array (rows, columns), got shape " + shape_text(a));
    if (a.shape(0) > INT32_MAX || a.shape(1) > INT32_MAX) throw Error(std::string(what) + " is too large");
    return a;
}

const char* kReportDoc = R"doc(
What rasterising boundaries did: tiles_used (tiles holding a boundary point), junctions
(tiles with three or four cut sides), cut_edges, merged_pieces (crossings beyond one per
cut edge, which share its segment, and a closed loop's even crossings of an edge it does
not cut), dropped_loops (closed loops cutting no edge: enclosing no sample, or all),
uncut_polylines (polylines crossing no sample edge), repeated_polylines (polylines given
before, the same points or a loop's from another start or the other way round: dropped),
max_distance (largest distance in pixels between the input boundaries inside the tile grid
and the stored segments).
)doc";

}  // namespace

RasterizeOptions raster_options(double corner_angle, int threads, long long max_crossings,
                                std::optional<int> point_bits) {
    RasterizeOptions o;
    if (point_bits) o.point_bits = *point_bits;
    if (!(corner_angle >= 0 && corner_angle <= 3.141592653589793))
        throw Error("corner_angle must lie in [0, pi] radians");
    o.corner_angle = corner_angle;
    o.threads = threads;
    o.max_crossings = max_crossings;
    return o;
}

Rasterized rasterize_boundaries(const py::object& boundaries, int width, int height, std::optional<double> scale,
                                const RasterizeOptions& o, const SvgLimits& svg_limits) {
    std::vector<Polyline> lines;
    std::string path;
    if (py::isinstance<py::str>(boundaries) || py::hasattr(boundaries, "__fspath__")) {
        path = boundaries.cast<std::filesystem::path>().string();
        py::gil_scoped_release release;
        lines = read_svg(path, width, height, scale, svg_limits);
    } else {
        if (scale) throw Error("scale applies to SVG files only; scale polylines yourself");
        const SvgLimits defaults;
        if (svg_limits.max_points != defaults.max_points) throw Error("max_points applies to SVG files only");
        if (svg_limits.max_shapes != defaults.max_shapes) throw Error("max_shapes applies to SVG files only");
        if (!py::isinstance<py::iterable>(boundaries))
            throw Error("boundaries must be an SVG file's path or a list of (N, 2) arrays, got " +
                        std::string(py::str(py::type::of(boundaries).attr("__name__"))));
        lines = polylines_from(boundaries.cast<py::iterable>(), "rasterize");
    }
    py::gil_scoped_release release;
    try {
        return rasterize(lines, width, height, o);
    } catch (const Error& e) {
        if (path.empty()) throw;
        throw Error(path + ": " + e.what());  // name the drawing, as the reader's own messages do
    }
}

Rasterized labels_to_codes(const py::object& labels_in, int factor, const RasterizeOptions& o) {
    py::array raw = map_array(labels_in, "label map");
    require_kind(raw, "iub", "label map", "integers");
    const auto a = converted<std::int64_t>(raw, "codes_from_labels", "labels", Copy::always);
    const int w = int(a.shape(1)), h = int(a.shape(0));
    const std::int64_t* d = a.data();
    py::gil_scoped_release release;
    return codes_from_labels(d, w, h, factor, o);
}

Rasterized mask_to_codes(const py::object& alpha_in, int factor, double level, const RasterizeOptions& o) {
    py::array raw = map_array(alpha_in, "mask");
    require_kind(raw, "fiub", "mask", "real numbers");
    const auto a = converted<double>(raw, "codes_from_mask", "mask", Copy::always);
    const int w = int(a.shape(1)), h = int(a.shape(0));
    const double* d = a.data();
    py::gil_scoped_release release;
    return codes_from_mask(d, w, h, factor, level, o);
}

py::list polylines_to_arrays(const std::vector<Polyline>& lines) {
    py::list out;
    for (const Polyline& line : lines) {
        py::array_t<double> a({py::ssize_t(line.size()), py::ssize_t(2)});
        double* d = a.mutable_data();
        for (std::size_t k = 0; k < line.size(); ++k) {
            d[2 * k] = line[k].x;
            d[2 * k + 1] = line[k].y;
        }
        out.append(a);
    }
    return out;
}

void bind_boundaries(py::module_& m) {
    ReportBinding<RasterReport>(m, "RasterReport", kReportDoc)
        .field("tiles_used", &RasterReport::tiles_used)
        .field("junctions", &RasterReport::junctions)
        .field("cut_edges", &RasterReport::cut_edges)
        .field("merged_pieces", &RasterReport::merged_pieces)
        .field("dropped_loops", &RasterReport::dropped_loops)
        .field("uncut_polylines", &RasterReport::uncut_polylines)
        .field("repeated_polylines", &RasterReport::repeated_polylines)
        .field("max_distance", &RasterReport::max_distance)
        .finish();

    py::class_<Rasterized>(m, "Rasterized", "Codes made from boundaries, and the report of how.")
        .def_readonly("width", &Rasterized::width)
        .def_readonly("height", &Rasterized::height)
        .def_property_readonly(
            "codes",
            [](py::object self) {
                return codes_array(self.cast<Rasterized&>().codes, self);
            },
            "The codes (height, width), uint8 with 3 point bits, else uint16, in the writers' canonical form.")
        .def_property_readonly(
            "point_bits", [](const Rasterized& r) { return r.codes.point_bits(); }, "Point bits of the codes.")
        .def_readonly("report", &Rasterized::report, "A RasterReport.")
        .def("__repr__", [](const Rasterized& r) {
            return "<Rasterized " + std::to_string(r.width) + "x" + std::to_string(r.height) + " tiles_used=" +
                   std::to_string(r.report.tiles_used) + " max_distance=" + std::to_string(r.report.max_distance) + ">";
        });

    const RasterizeOptions defaults;
    const SvgLimits svg_defaults;
    m.attr("DEFAULT_POINT_BITS") = defaults.point_bits;  // for new boundaries (spec section 2a)
    m.attr("MASK_LEVEL") = kMaskLevel;  // where a soft mask's boundaries run unless told otherwise
    m.def(
        "rasterize",
        [](const py::object& boundaries, int width, int height, std::optional<double> scale, double corner_angle,
           int threads, long long max_crossings, std::size_t max_points, std::size_t max_shapes,
           std::optional<int> point_bits) {
            SvgLimits limits;
            limits.max_points = max_points;
            limits.max_shapes = max_shapes;
            return rasterize_boundaries(boundaries, width, height, scale,
                                        raster_options(corner_angle, threads, max_crossings, point_bits), limits);
        },
        py::arg("boundaries"), py::arg("width"), py::arg("height"), py::kw_only(), py::arg("scale") = py::none(),
        py::arg("corner_angle") = defaults.corner_angle, py::arg("threads") = defaults.threads,
        py::arg("max_crossings") = defaults.max_crossings, py::arg("max_points") = svg_defaults.max_points,
        py::arg("max_shapes") = svg_defaults.max_shapes, py::arg("point_bits") = py::none(), R"doc(
Codes for a width x height image from vector boundaries, following the spec's rules: one
boundary point per tile, segments between 4-adjacent tiles, and every sample edge the
boundaries separate cut and no other. An open polyline separates every edge it crosses; a
closed loop the edges whose two samples lie on different sides of it, so a loop enclosing
no sample is dropped. Crossings sharing one edge merge into its segment.
(cpp/include/bixels/rasterize.hpp has the full rules, with how points are placed.)

boundaries: an SVG file (read as read_svg reads it; scale overrides fitting its canvas to
the image) or a list of (N, 2) arrays of (x, y) sample coordinates, closed where the last
point repeats the first. corner_angle: vertices turning by more than this (radians) are
kept as boundary points. threads: 0 for all cores; the result is the same for any number.
max_crossings: the work limit, tile sides the boundaries may cross (counted before any
work; each costs a few hundred bytes). max_points, max_shapes: the SVG reader's work
limits (read_svg). point_bits: p, 3 to 7 (spec section 2a), boundary points on a 2^p grid
per sample; None: DEFAULT_POINT_BITS.

Returns a Rasterized: .codes ((height, width), uint8 for 3 point bits, else uint16) and
.report (a RasterReport).
)doc");

    m.def("boundaries",
          [](const Image& img) {
              const CodesRead read(img, "boundaries");
              return polylines_to_arrays(chain_polylines(boundary_graph(read.grid())));
          },
          py::arg("img"),
          R"doc(
The boundary graph of a BixelImage as a list of float64 (N, 2) arrays of (x, y) sample
coordinates: chains between junctions and ends, then closed loops (first point repeated). A
side cut on the edge of the tile grid runs on perpendicular to the image's outer edge, half
a sample beyond the outermost samples.
)doc");

    m.def("codes_from_labels",
          [](const py::object& labels, int factor, double corner_angle, int threads, long long max_crossings,
             std::optional<int> point_bits) {
              return labels_to_codes(labels, factor, raster_options(corner_angle, threads, max_crossings, point_bits));
          },
          py::arg("labels"), py::arg("factor") = 1, py::arg("corner_angle") = defaults.corner_angle,
          py::arg("threads") = defaults.threads, py::arg("max_crossings") = defaults.max_crossings,
          py::arg("point_bits") = py::none(), R"doc(
Codes from an integer label map of shape (H * factor, W * factor): every sample edge joining
samples of different labels is cut, and the boundary points follow the labels' boundaries
(at factor 1, midway between the samples; at higher factors, as the finer map places them).
Returns Rasterized for the W x H samples. Other arguments as in rasterize.
)doc");

    m.def("codes_from_mask",
          [](const py::object& alpha, int factor, double level, double corner_angle, int threads,
             long long max_crossings, std::optional<int> point_bits) {
              return mask_to_codes(alpha, factor, level,
                                   raster_options(corner_angle, threads, max_crossings, point_bits));
          },
          py::arg("alpha"), py::arg("factor") = 1, py::arg("level") = kMaskLevel,
          py::arg("corner_angle") = defaults.corner_angle, py::arg("threads") = defaults.threads,
          py::arg("max_crossings") = defaults.max_crossings, py::arg("point_bits") = py::none(), R"doc(
Codes from a soft mask (alpha) of shape (H * factor, W * factor): its level iso-contours,
found by marching squares with linear interpolation, rasterised as vector boundaries.
Returns Rasterized for the W x H samples. Other arguments as in rasterize.
)doc");

    m.def("mask_contours",
          [](const py::object& alpha_in, int factor, double level) {
              py::array raw = map_array(alpha_in, "mask");
              require_kind(raw, "fiub", "mask", "real numbers");
              const auto a = converted<double>(raw, "mask_contours", "mask");
              return polylines_to_arrays(mask_contours(a.data(), int(a.shape(1)), int(a.shape(0)), factor, level));
          },
          py::arg("alpha"), py::arg("factor") = 1, py::arg("level") = kMaskLevel,
          "The mask's level iso-contours as (N, 2) arrays in sample coordinates (what codes_from_mask rasterises).");
}

}  // namespace bixels::python
