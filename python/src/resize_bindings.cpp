// bixels._core: resizing and warping bixel images into bixel images.
#include <cmath>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "report_binding.hpp"
#include "bixels/error.hpp"
#include "bixels/resample.hpp"
#include "bixels/resize.hpp"

namespace bixels::python {
namespace {

const Image& image_arg(const py::object& img, const char* what) {
    if (!py::isinstance<Image>(img))
        throw Error(std::string(what) + ": img must be a BixelImage, got " +
                    std::string(py::str(py::type::of(img).attr("__name__"))));
    return img.cast<const Image&>();
}

double real_arg(const py::handle& v, const std::string& what) {
    if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
                                          py::hasattr(v, "__float__")))
        throw Error(what + " must be a number, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
    return v.cast<double>();
}

// size=(width, height), or false for None.
bool size_arg(const py::object& size, const char* what, int& width, int& height) {
    if (size.is_none()) return false;
    parse_size(size, what, width, height);
    return true;
}

py::object with_report(Image out, const ResizeReport& report, bool return_report) {
    if (return_report) return py::make_tuple(std::move(out), report);
    return py::cast(std::move(out));
}

// The options both take; point_bits None keeps the source's.
ResampleOptions resample_options(int threads, long long max_crossings, std::optional<int> point_bits) {
    ResampleOptions opt;
    opt.threads = threads;
    opt.raster.max_crossings = max_crossings;
    if (point_bits) {
        CodeGrid::check_point_bits(*point_bits, "point_bits");  // 0 means "the source's" in C++ only
        opt.point_bits = *point_bits;
    }
    return opt;
}

py::object resize_image(const py::object& img_in, const py::object& scale, const py::object& size, int threads,
                        bool return_report, long long max_crossings, std::optional<int> point_bits) {
    const Image& img = image_arg(img_in, "resize");
    const ResampleOptions opt = resample_options(threads, max_crossings, point_bits);
    int width = 0, height = 0;
    const bool sized = size_arg(size, "resize", width, height);
    if (sized == !scale.is_none())
        throw Error("resize: give either scale or size=(width, height), " + std::string(sized ? "not both" : "got neither"));
    double sx = 0, sy = 0;
    if (!sized) {
        if (py::isinstance<py::sequence>(scale) && !py::isinstance<py::str>(scale)) {
            if (py::len(scale) != 2)
                throw Error("resize: scale must be a number or (sx, sy), got " + std::string(py::str(py::repr(scale))));
            sx = real_arg(scale.cast<py::sequence>()[0], "resize: scale sx");
            sy = real_arg(scale.cast<py::sequence>()[1], "resize: scale sy");
        } else {
            sx = sy = real_arg(scale, "resize: scale");
        }
    }
    ResizeReport report;
    Image out;
    const ImageRead read(img, "resize");
    {
        py::gil_scoped_release release;
        out = sized ? resize_to(read.image(), width, height, opt, &report)
                    : resize(read.image(), sx, sy, opt, &report);
    }
    return with_report(std::move(out), report, return_report);
}

py::object warp_bixels_image(const py::object& img_in, const py::object& transform, const py::object& size,
                             int threads, bool return_report, long long max_crossings,
                             std::optional<int> point_bits) {
    const Image& img = image_arg(img_in, "warp_bixels");
    const Transform t = to_transform(transform);
    int width = t.field_width ? t.field_width : img.width(), height = t.field_width ? t.field_height : img.height();
    if (size_arg(size, "warp_bixels", width, height) && t.field_width &&
        (width != t.field_width || height != t.field_height))
        throw Error("warp_bixels: the displacement field is " + std::to_string(t.field_width) + " x " +
                    std::to_string(t.field_height) + " samples, so size must be (" + std::to_string(t.field_width) +
                    ", " + std::to_string(t.field_height) + "), got (" + std::to_string(width) + ", " +
                    std::to_string(height) + ")");
    const ResampleOptions opt = resample_options(threads, max_crossings, point_bits);
    ResizeReport report;
    Image out;
    const ImageRead read(img, "warp_bixels");
    {
        py::gil_scoped_release release;  // a callable transform takes the GIL back while it runs
        out = warp_bixels(read.image(), *t.inverse, t.forward.get(), width, height, opt, &report);
    }
    return with_report(std::move(out), report, return_report);
}

const char* kReportDoc = R"doc(
What resizing or warping a bixel image did. raster: the RasterReport of rasterising the
mapped boundaries into the new codes (its max_distance: the largest deviation of the new
boundaries from the mapped old ones, in new samples). source_points, source_junctions: the
source's boundary points and junctions. merged_points: source points that fell into a new
tile already holding one (the rasteriser keeps one point per tile). vanished_regions:
source regions (connected components of samples over intact sample edges) that no new
sample falls in; dropped_regions of them were islands inside one other region, whose
boundaries (dropped_segments source segments) were dropped. averaged_samples: new samples
averaged over their footprint (where the map shrinks); region_limited_samples: those whose
footprint reached into another region, which was left out of the average.
unmapped_points: boundary points the map could not take, left out. max_inverse_residual:
with only an inverse transform, the largest |inverse(q) - p| of the boundary points placed
by Newton's method, in source samples.
)doc";

}  // namespace

void bind_resize(py::module_& m) {
    ReportBinding<ResizeReport>(m, "ResizeReport", kReportDoc)
        .field("raster", &ResizeReport::raster)
        .field("source_points", &ResizeReport::source_points)
        .field("source_junctions", &ResizeReport::source_junctions)
        .field("merged_points", &ResizeReport::merged_points)
        .field("vanished_regions", &ResizeReport::vanished_regions)
        .field("dropped_regions", &ResizeReport::dropped_regions)
        .field("dropped_segments", &ResizeReport::dropped_segments)
        .field("averaged_samples", &ResizeReport::averaged_samples)
        .field("region_limited_samples", &ResizeReport::region_limited_samples)
        .field("unmapped_points", &ResizeReport::unmapped_points)
        .field("max_inverse_residual", &ResizeReport::max_inverse_residual)
        .finish();

    const long long max_crossings = RasterizeOptions{}.max_crossings;
    m.def("resize", &resize_image, py::arg("img"), py::arg("scale") = py::none(), py::kw_only(),
          py::arg("size") = py::none(), py::arg("threads") = 0, py::arg("return_report") = false,
          py::arg("max_crossings") = max_crossings, py::arg("point_bits") = py::none(), R"doc(
A BixelImage on a new sample grid (paper section 4.2): scale (a number, or (sx, sy)) gives
round(W * sx) x round(H * sy) samples, halves up; size=(width, height) gives that grid.
New sample X sits at source (X + 0.5) / s - 0.5 on each axis, as OpenImageIO's resize.
Enlarging evaluates the source there, region by region; reducing averages each new
sample's footprint on its own side of the boundaries only. The boundaries are mapped to the
new grid and rasterised again; islands too small for it are dropped. return_report=True
returns (BixelImage, ResizeReport). threads: 0 = all cores. max_crossings: the rasteriser's
work limit (rasterize). point_bits: the new codes' (3 to 7); None keeps the source's.
)doc");

    m.def("warp_bixels", &warp_bixels_image, py::arg("img"), py::arg("transform"), py::arg("size") = py::none(),
          py::arg("threads") = 0, py::arg("return_report") = false, py::arg("max_crossings") = max_crossings,
          py::arg("point_bits") = py::none(), R"doc(
The bixel image resampled through a transform into a new BixelImage of size=(width,
height) samples (default: a displacement field's size, else the source's). transform: a
(2, 3) affine matrix source -> destination, a callable f(x, y) -> (xs, ys) taking
destination coordinates to source ones, or an (H, W, 2) displacement field at the
destination samples (source = p + field(p)), as bixels.warp takes it. The new image keeps
the source's model. Samples: the source evaluated at the inverse-mapped position where the
map enlarges, its region-aware footprint average where it shrinks. Boundaries: mapped forward (recovered by Newton's method when only the inverse is
given), subdivided to at most 0.25 destination samples per segment under non-affine maps,
and rasterised again. return_report=True returns (BixelImage, ResizeReport). max_crossings:
the rasteriser's work limit (rasterize). point_bits: as in resize.
)doc");
}

}  // namespace bixels::python
