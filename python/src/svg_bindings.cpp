// Reading boundaries from SVG drawings: bixels/svg_reader.hpp, the one SVG reader, for
// bixels.svg (and through it bixels.rasterize and bixels.make).
#include <filesystem>
#include <optional>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "bixels/svg_reader.hpp"

namespace bixels::python {

void bind_svg(py::module_& m) {
    m.attr("SVG_CHORD_TOLERANCE") = kSvgChordTolerance;

    m.def(
        "read_svg",
        [](const std::filesystem::path& path, int width, int height, std::optional<double> scale) {
            std::vector<Polyline> lines;
            {
                py::gil_scoped_release release;
                lines = read_svg(path.string(), width, height, scale);
            }
            return polylines_to_arrays(lines);
        },
        py::arg("path"), py::arg("width"), py::arg("height"), py::arg("scale") = py::none(), R"doc(
The boundaries drawn in an SVG file as float64 (N, 2) arrays of (x, y) sample coordinates, for
a width x height image. SVG user units are the image's pixels, pixel (i, j) covering
[i, i+1] x [j, j+1], so SVG point (u, v) is sample point (u - 0.5, v - 0.5); the drawing's
canvas (its width x height, else its viewBox) is fitted to the image unless scale (image pixels
per SVG pixel) is given. Paths (lines, arcs, quadratic and cubic curves), polylines, polygons,
lines, rects, circles and ellipses count, through nested groups, nested <svg>, <use>,
transforms and units; curves are flattened to within SVG_CHORD_TOLERANCE pixel. Closed shapes
repeat their first point. Embedded images are skipped; text is refused.

Raises BixelsFileError when the file cannot be read, BixelsError (naming the file, and the
element and its line where there is one) when it is not an SVG this reads, holds no
boundaries, or is too large to read (over 2 million points, 200,000 path commands, 40,000
shapes, or elements nested over 200 deep).
)doc");
}

}  // namespace bixels::python
