// Shared declarations of the bixels._core binding files: one file per concept, each
// adding its part to the module.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bixels/coordinate_map.hpp"
#include "bixels/image.hpp"
#include "bixels/polyline.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"
#include "bixels/render.hpp"

namespace bixels::python {

namespace py = pybind11;

void bind_image(py::module_& m);
void bind_io(py::module_& m);
void bind_render(py::module_& m);
void bind_make(py::module_& m);
void bind_boundaries(py::module_& m);
void bind_svg(py::module_& m);
void bind_resize(py::module_& m);
void bind_warp(py::module_& m);

// np.asarray for the bindings: anything array-like, else an Error naming `what`.
py::array as_array(const py::handle& obj, const std::string& what);
// Throws an Error unless the array's dtype kind is one of `kinds` (numpy's letters, e.g.
// "fiu" for real numbers): "<what> must hold <expected>, got dtype ...".
void require_kind(const py::array& a, const char* kinds, const std::string& what, const char* expected);
// Render's keyword arguments as options (the filter and model by name, model None: the
// image's); checked where used.
RenderOptions render_options(double scale, int supersample, bool antialias, int threads,
                             const std::string& filter, const py::object& model);
// bixels.rasterize, codes_from_labels and codes_from_mask (boundary_bindings.cpp), for make.
// Options checked (corner_angle in [0, pi]); the others are checked by the rasteriser.
RasterizeOptions raster_options(double corner_angle, int threads, long long max_crossings);
Rasterized rasterize_boundaries(const py::object& boundaries, int width, int height, std::optional<double> scale,
                                const RasterizeOptions& options, const SvgLimits& svg_limits = {});
Rasterized labels_to_codes(const py::object& labels, int factor, const RasterizeOptions& options);
Rasterized mask_to_codes(const py::object& alpha, int factor, double level, const RasterizeOptions& options);
// A BixelImage from Python's arguments (image_bindings.cpp): BixelImage(samples, codes, ...).
Image image_from_arrays(const py::object& samples, const py::object& codes, const py::object& channel_names,
                        const std::string& model);
// Polylines as a list of float64 (N, 2) numpy arrays of (x, y).
py::list polylines_to_arrays(const std::vector<Polyline>& lines);
// size=(width, height): two whole numbers from 1 to INT_MAX, else an Error naming `what`.
void parse_size(const py::object& size, const std::string& what, int& width, int& height);
// "(H, W, C)": an array's shape as numpy prints it.
std::string shape_text(const py::array& a);

// A Python transform for resampling, in one of three forms: a (2, 3) affine matrix mapping
// source sample coordinates to destination ones; a callable f(x, y) -> (xs, ys) taking
// float64 arrays of destination coordinates to source ones (the inverse map); or a
// displacement field, an (H, W, 2) array at the destination samples with source = p + d(p).
struct Transform {
    std::unique_ptr<CoordinateMap> inverse;  // destination -> source, always set
    std::unique_ptr<CoordinateMap> forward;  // source -> destination, set for affine only
    int field_width = 0, field_height = 0;   // a displacement field's size, else 0
};
Transform to_transform(const py::object& transform);

// A float32 (H, W, C) numpy view of the image's samples that keeps `owner` alive.
py::array_t<float> samples_view(Image& img, py::handle owner);

}  // namespace bixels::python
