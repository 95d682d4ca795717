// Reading boundaries from SVG drawings: bixels/svg_reader.hpp, the one SVG reader, for
// bixels.svg (and through it bixels.rasterize and bixels.make).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "bixels/svg_reader.hpp"

namespace bixels::python {

void bind_svg(py::module_& m) {
    m.attr("SVG_CHORD_TOLERANCE") = kSvgChordTolerance;

    // The fixed limits from their one place; the others' defaults show in the signature.
    static const std::string read_svg_doc = std::string(R"doc(
The boundaries drawn in an SVG file as float64 (N, 2) arrays of (x, y) sample coordinates, for
a width x height image. SVG user units are the image's pixels, pixel (i, j) covering
[i, i+1] x [j, j+1], so SVG point (u, v) is sample point (u - 0.5, v - 0.5); the drawing's
canvas (its width x height, else its viewBox) is fitted to the image unless scale (image pixels
per SVG pixel) is given. Paths (lines, arcs, quadratic and cubic curves), polylines, polygons,
lines, rects, circles and ellipses count, through nested groups, nested <svg>, <use>,
transforms and units; curves are flattened to within SVG_CHORD_TOLERANCE pixel. Closed shapes
repeat their first point. Embedded images are skipped; text is refused.

Work limits, beyond which a drawing is refused rather than left to exhaust memory and time:
max_points, points as written (each path command's points, repeats after one command letter
included, a closepath as one, each pair of a points list; <use> copies count again) and again
the points the shapes flatten to; max_shapes, shape elements (<use> copies included; elements
of any kind may number ten times this).
Elements nested over )doc") +
                                          std::to_string(kSvgMaxDepth) + " deep and files over " +
                                          std::to_string(kSvgMaxBytes >> 20) + R"doc( MiB are refused too.

Raises BixelsFileError when the file cannot be read (or is not a regular file), BixelsError
(naming the file, and the element and its line where there is one) when it is not an SVG
this reads, holds no boundaries, or exceeds a limit (naming it and how to raise it).
)doc";

    m.def(
        "read_svg",
        [](const std::filesystem::path& path, int width, int height, std::optional<double> scale,
           std::size_t max_points, std::size_t max_shapes) {
            SvgLimits limits;
            limits.max_points = max_points;
            limits.max_shapes = max_shapes;
            std::vector<Polyline> lines;
            {
                py::gil_scoped_release release;
                lines = read_svg(path.string(), width, height, scale, limits);
            }
            return polylines_to_arrays(lines);
        },
        py::arg("path"), py::arg("width"), py::arg("height"), py::arg("scale") = py::none(),
        py::arg("max_points") = SvgLimits{}.max_points, py::arg("max_shapes") = SvgLimits{}.max_shapes,
        read_svg_doc.c_str());
}

}  // namespace bixels::python
