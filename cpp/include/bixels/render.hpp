// Display: bixels to anti-aliased pixels at any scale (spec section 6, paper section 5).
//
// Output pixel (u, v) of a render at scale s has its centre at sample coordinate
// ((u + 0.5) / s - 0.5, (v + 0.5) / s - 0.5). Under the model Area (the default) it is the
// bixel image filtered over the pixel's footprint: the boundary-free bilinear part exactly
// (bilinear_axis.hpp), the residue (with-boundaries minus bilinear) from q x q supersamples
// where the footprint meets a boundary tile. Under the model Paper the bilinear part is
// taken at the pixel centre instead.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <optional>

#include "bixels/display_model.hpp"
#include "bixels/image.hpp"

namespace bixels {

struct RenderOptions {
    double scale = 1.0;        // > 0; output is round(W * scale) x round(H * scale)
    int supersample = 4;       // q: q x q residue samples per output pixel
    bool antialias = true;     // false: point-sample the bixel image at pixel centres
    RenderFilter filter = RenderFilter::Box;
    std::optional<DisplayModel> model;  // empty: the image's own (Image::model)
    int threads = 0;           // 0: all cores
};

// The model a display of `img` with `opt` uses.
inline DisplayModel display_model(const Image& img, const RenderOptions& opt) {
    return opt.model.value_or(img.model());
}

// An output pixel window [x0, x1) x [y0, y1).
struct RenderRoi {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

// Throws bixels::Error naming the first option out of range.
void check_render_options(const RenderOptions& opt);

// Output size of a render at `scale`; throws bixels::Error for a scale that is not
// positive and finite or an output too large to address.
void render_size(const Image& img, double scale, int& width, int& height);

// Throws bixels::Error, naming the operation, unless roi is a non-empty window inside a
// width x height output.
void check_roi_inside(const RenderRoi& roi, int width, int height, const char* operation);

// Throws bixels::Error unless roi is a non-empty window inside the output at `scale`.
void check_render_roi(const Image& img, double scale, const RenderRoi& roi);

// Write-into form: renders `roi` (inside the output size) into out, row-major
// (roi.height, roi.width, channels).
void render(float* out, const Image& img, const RenderOptions& opt, const RenderRoi& roi);

// Result-returning form: the whole output, (height, width, channels).
std::vector<float> render(const Image& img, const RenderOptions& opt);

// Strip by strip, for outputs too large to hold: calls sink(y0, rows, data) for
// consecutive strips of at most strip_rows output rows, in order, top to bottom.
void render_strips(const Image& img, const RenderOptions& opt, int strip_rows,
                   const std::function<void(int y0, int rows, const float* data)>& sink);

}  // namespace bixels
