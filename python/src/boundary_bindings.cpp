// Boundaries in and out: polylines and label maps to codes, and an image's boundary graph
// back to polylines.
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/labels.hpp"
#include "bixels/rasterize.hpp"

namespace bixels::python {

namespace {

std::vector<Polyline> polylines_from(const py::iterable& items) {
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
        auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
        const double* d = a.data();
        Polyline line(std::size_t(a.shape(0)));
        for (std::size_t k = 0; k < line.size(); ++k) line[k] = {d[2 * k], d[2 * k + 1]};
        out.push_back(std::move(line));
        ++index;
    }
    return out;
}

RasterizeOptions options_from(double corner_angle, int threads, long long max_crossings) {
    RasterizeOptions o;
    if (!(corner_angle >= 0 && corner_angle <= 3.141592653589793))
        throw Error("corner_angle must lie in [0, pi] radians");
    o.corner_angle = corner_angle;
    o.threads = threads;
    o.max_crossings = max_crossings;
    return o;
}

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
uncut_polylines (polylines crossing no sample edge), max_distance (largest distance in
pixels between the input boundaries inside the tile grid and the stored segments).
)doc";

}  // namespace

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
    py::class_<RasterReport>(m, "RasterReport", kReportDoc)
        .def_readonly("tiles_used", &RasterReport::tiles_used)
        .def_readonly("junctions", &RasterReport::junctions)
        .def_readonly("cut_edges", &RasterReport::cut_edges)
        .def_readonly("merged_pieces", &RasterReport::merged_pieces)
        .def_readonly("dropped_loops", &RasterReport::dropped_loops)
        .def_readonly("uncut_polylines", &RasterReport::uncut_polylines)
        .def_readonly("max_distance", &RasterReport::max_distance)
        .def("as_dict",
             [](const RasterReport& r) {
                 py::dict d;
                 d["tiles_used"] = r.tiles_used;
                 d["junctions"] = r.junctions;
                 d["cut_edges"] = r.cut_edges;
                 d["merged_pieces"] = r.merged_pieces;
                 d["dropped_loops"] = r.dropped_loops;
                 d["uncut_polylines"] = r.uncut_polylines;
                 d["max_distance"] = r.max_distance;
                 return d;
             },
             "The report's fields as a dict.")
        .def("__repr__", [](const RasterReport& r) {
            return "<RasterReport tiles_used=" + std::to_string(r.tiles_used) +
                   " junctions=" + std::to_string(r.junctions) + " cut_edges=" + std::to_string(r.cut_edges) +
                   " merged_pieces=" + std::to_string(r.merged_pieces) +
                   " dropped_loops=" + std::to_string(r.dropped_loops) +
                   " uncut_polylines=" + std::to_string(r.uncut_polylines) +
                   " max_distance=" + std::to_string(r.max_distance) + ">";
        });

    py::class_<Rasterized>(m, "Rasterized", "Codes made from boundaries, and the report of how.")
        .def_readonly("width", &Rasterized::width)
        .def_readonly("height", &Rasterized::height)
        .def_property_readonly(
            "codes",
            [](py::object self) {
                Rasterized& r = self.cast<Rasterized&>();
                return py::array_t<std::uint8_t>({py::ssize_t(r.height), py::ssize_t(r.width)},
                                                 {py::ssize_t(r.width), py::ssize_t(1)}, r.codes.data(), self);
            },
            "The code bytes, uint8 (height, width), in the writers' canonical form.")
        .def_readonly("report", &Rasterized::report, "A RasterReport.")
        .def("__repr__", [](const Rasterized& r) {
            return "<Rasterized " + std::to_string(r.width) + "x" + std::to_string(r.height) + " tiles_used=" +
                   std::to_string(r.report.tiles_used) + " max_distance=" + std::to_string(r.report.max_distance) + ">";
        });

    const RasterizeOptions defaults;
    m.def("rasterize_polylines",
          [](const py::iterable& boundaries, int width, int height, double corner_angle, int threads,
             long long max_crossings) {
              const RasterizeOptions o = options_from(corner_angle, threads, max_crossings);
              const std::vector<Polyline> lines = polylines_from(boundaries);
              py::gil_scoped_release release;
              return rasterize(lines, width, height, o);
          },
          py::arg("boundaries"), py::arg("width"), py::arg("height"),
          py::arg("corner_angle") = defaults.corner_angle, py::arg("threads") = defaults.threads,
          py::arg("max_crossings") = defaults.max_crossings, R"doc(
Codes for a width x height image from polylines: a list of (N, 2) arrays of (x, y) sample
coordinates; a polyline whose last point repeats its first is a closed loop. Vertices turning
by more than corner_angle (radians) are corners, kept as boundary points. threads: 0 for all
cores; the result is the same for any number. max_crossings: the work limit, tile sides the
polylines may cross (counted before any work; each costs a few hundred bytes), beyond which
they are refused. Returns Rasterized.
)doc");

    m.def("boundaries",
          [](const Image& img) { return polylines_to_arrays(boundary_polylines(img)); }, py::arg("img"),
          R"doc(
The boundary graph of a BixelImage as a list of float64 (N, 2) arrays of (x, y) sample
coordinates: chains between junctions and ends, then closed loops (first point repeated). A
side cut on the edge of the tile grid runs on perpendicular to the image's outer edge, half
a sample beyond the outermost samples.
)doc");

    m.def("codes_from_labels",
          [](const py::object& labels_in, int factor, double corner_angle, int threads, long long max_crossings) {
              py::array raw = map_array(labels_in, "label map");
              require_kind(raw, "iub", "label map", "integers");
              auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
              const RasterizeOptions o = options_from(corner_angle, threads, max_crossings);
              const int w = int(a.shape(1)), h = int(a.shape(0));
              const std::int64_t* d = a.data();
              py::gil_scoped_release release;
              return codes_from_labels(d, w, h, factor, o);
          },
          py::arg("labels"), py::arg("factor") = 1, py::arg("corner_angle") = defaults.corner_angle,
          py::arg("threads") = defaults.threads, py::arg("max_crossings") = defaults.max_crossings,
          R"doc(
Codes from an integer label map of shape (H * factor, W * factor): every sample edge joining
samples of different labels is cut, and the boundary points follow the labels' boundaries
(at factor 1, midway between the samples; at higher factors, as the finer map places them).
Returns Rasterized for the W x H samples.
)doc");

    m.def("codes_from_mask",
          [](const py::object& alpha_in, int factor, double level, double corner_angle, int threads,
             long long max_crossings) {
              py::array raw = map_array(alpha_in, "mask");
              require_kind(raw, "fiub", "mask", "real numbers");
              auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
              const RasterizeOptions o = options_from(corner_angle, threads, max_crossings);
              const int w = int(a.shape(1)), h = int(a.shape(0));
              const double* d = a.data();
              py::gil_scoped_release release;
              return codes_from_mask(d, w, h, factor, level, o);
          },
          py::arg("alpha"), py::arg("factor") = 1, py::arg("level") = 0.5,
          py::arg("corner_angle") = defaults.corner_angle, py::arg("threads") = defaults.threads,
          py::arg("max_crossings") = defaults.max_crossings, R"doc(
Codes from a soft mask (alpha) of shape (H * factor, W * factor): its level iso-contours,
found by marching squares with linear interpolation, rasterised as vector boundaries.
Returns Rasterized for the W x H samples.
)doc");

    m.def("mask_contours",
          [](const py::object& alpha_in, int factor, double level) {
              py::array raw = map_array(alpha_in, "mask");
              auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
              return polylines_to_arrays(mask_contours(a.data(), int(a.shape(1)), int(a.shape(0)), factor, level));
          },
          py::arg("alpha"), py::arg("factor") = 1, py::arg("level") = 0.5,
          "The mask's level iso-contours as (N, 2) arrays in sample coordinates (what codes_from_mask rasterises).");
}

}  // namespace bixels::python
