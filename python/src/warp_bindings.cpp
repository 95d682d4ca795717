// bixels._core: warp to pixels (bixels.warp's pixel output).
#include <cmath>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/warp.hpp"

namespace bixels::python {

namespace {

// None (clamp to edge), one number for every channel, or one per channel.
std::vector<float> parse_background(const py::object& background, int channels) {
    if (background.is_none()) return {};
    py::array a = as_array(background, "background");
    require_kind(a, "fiub", "background", "numbers");
    const auto values = converted<float>(a, "warp", "background");
    if (a.ndim() == 0) return std::vector<float>(std::size_t(channels), values.data()[0]);
    if (a.ndim() != 1)
        throw Error("background must be a number or one value per channel, got shape " + shape_text(a));
    return std::vector<float>(values.data(), values.data() + values.size());
}

py::array_t<float> warp_pixels(const Image& img, const py::object& transform, double scale,
                               const py::object& size, int supersample, bool antialias,
                               const std::string& filter, const py::object& model,
                               const py::object& background, int threads) {
    const Transform t = to_transform(transform);
    WarpOptions opt;
    opt.display = render_options(scale, supersample, antialias, threads, filter, model);
    if (!size.is_none()) {
        parse_size(size, "warp", opt.width, opt.height);
    } else if (t.field_width) {
        opt.width = t.field_width;
        opt.height = t.field_height;
    } else {
        opt.width = img.width();
        opt.height = img.height();
    }
    opt.background = parse_background(background, img.channels());
    int width, height;
    warp_size(opt, width, height);  // before allocating the output
    py::array_t<float> out = output_pixels(width, height, img.channels(), "warp");
    float* o = out.mutable_data();
    const ImageRead read(img, "warp");
    {
        // A callable map takes the GIL back for each batch, on this thread.
        py::gil_scoped_release release;
        warp(o, read.image(), *t.inverse, opt, RenderRoi{0, 0, width, height});
    }
    return out;
}

}  // namespace

void bind_warp(py::module_& m) {
    const RenderOptions defaults;
    m.def("warp", &warp_pixels, py::arg("img"), py::arg("transform"), py::arg("scale") = defaults.scale,
          py::arg("size") = py::none(), py::arg("supersample") = defaults.supersample,
          py::arg("antialias") = defaults.antialias, py::arg("filter") = filter_name(defaults.filter),
          py::arg("model") = py::none(), py::arg("background") = py::none(), py::arg("threads") = defaults.threads,
          R"doc(
The image moved by `transform`, then shown enlarged by `scale` as anti-aliased pixels
(paper section 4.2); bixels.warp_bixels gives the warped bixels instead.

Coordinates are sample coordinates: sample (x, y) sits at the point (x, y), y down.
`transform` is one of
- a (2, 3) affine matrix taking source points to destination points,
  x' = m[0,0] x + m[0,1] y + m[0,2], y' = m[1,0] x + m[1,1] y + m[1,2];
- a callable f(x, y) -> (xs, ys), the *inverse* map: given float64 arrays of destination
  coordinates it returns the source coordinates shown there, arrays of the same size. It
  is called from the calling thread in large batches; its exceptions propagate;
- a displacement field, an (H, W, 2) array at the destination samples: destination point p
  shows source point p + field(p), the field interpolated bilinearly.
bixels.transforms makes rotations, swirls, homographies and fields.

The destination has size = (width, height) samples: by default the field's size for a
displacement field, else the source image's. Returns float32 (round(height * scale),
round(width * scale), C) as bixels.render does: output pixel (u, v) has its centre at
destination point ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5). The display options
(model, filter, supersample, antialias) are render's, with its defaults: under the model
"area" (the image's unless `model` says otherwise) the value is the bixel image filtered
over the pixel's mapped footprint, estimated from its supersample x supersample
inverse-mapped points; under "paper" it is the boundary-free bilinear image at the
inverse-mapped centre plus the filtered residue at those points. Boundaries stay sharp
under any warp; with the identity the result is bixels.render(img, scale) (under "area" to
the supersampling's error, as render integrates the bilinear part exactly).
antialias=False point-samples the bixel image at the mapped pixel centres.

background=None: source points outside the samples take the value at the nearest point of
the image, as evaluation does. A background (one number, or one value per channel) makes
the image cover [-0.5, W - 0.5] x [-0.5, H - 0.5] and the filtered share of supersamples
outside it show the background: an anti-aliased edge (a zero background with premultiplied
alpha makes the outside transparent). threads: 0 = all cores.
)doc");
}

}  // namespace bixels::python
