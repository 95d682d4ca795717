// Warps: bixels moved by a coordinate map and displayed as anti-aliased pixels (paper
// section 4.2 and Figure 9; the display of spec section 6 generalised).
//
// The destination is a grid of width x height samples, shown at `scale` as render shows an
// image: output pixel (u, v) has its centre at destination sample coordinate
// ((u + 0.5) / s - 0.5, (v + 0.5) / s - 0.5), and its q x q supersamples and filter are
// render's. The inverse map takes destination points to the source points they show.
// Under the model Area (render's model option, else the image's) an output pixel is the
// bixel image at its inverse-mapped supersamples, filtered by render's box or tent; under
// Paper it is the boundary-free bilinear image at its inverse-mapped centre plus the
// residue (bixel minus bilinear) at those supersamples, filtered. With the identity map the
// warp is render: to float rounding under Paper, to the supersamples' estimate of the
// bilinear part (which render integrates exactly) under Area.
//
// Source points outside the samples clamp to the edge, as evaluation does, unless a
// background is given: then the source image covers [-0.5, W - 0.5] x [-0.5, H - 0.5] (its
// pixels' footprint) and the filtered share of supersamples falling outside it shows the
// background instead, so the warped picture's edges are anti-aliased too.
#pragma once

#include <functional>
#include <vector>

#include "bixels/coordinate_map.hpp"
#include "bixels/image.hpp"
#include "bixels/render.hpp"

namespace bixels {

struct WarpOptions {
    RenderOptions display;        // scale, supersample, filter, model, antialias, threads: as render
    int width = 0, height = 0;    // destination size in destination samples
    std::vector<float> background;  // empty: clamp to edge; else one value per channel
};

// Output size in pixels, round(width * scale) x round(height * scale); throws
// bixels::Error for a bad scale or destination size, or an output too large to address.
void warp_size(const WarpOptions& opt, int& width, int& height);

// Write-into form: renders `roi` (inside the output size) into out, row-major
// (roi.height, roi.width, channels). A map that is not thread_safe() is called from this
// thread only, in batches of many rows of supersamples; others inside the worker threads.
// Throws bixels::Error when the map gives a non-finite source point; whatever the map
// throws passes through.
void warp(float* out, const Image& img, const CoordinateMap& inverse, const WarpOptions& opt,
          const RenderRoi& roi);

// Result-returning form: the whole output, (height, width, channels).
std::vector<float> warp(const Image& img, const CoordinateMap& inverse, const WarpOptions& opt);

// Strip by strip, as render_strips: sink(y0, rows, data) for consecutive strips of at most
// strip_rows output rows, top to bottom.
void warp_strips(const Image& img, const CoordinateMap& inverse, const WarpOptions& opt,
                 int strip_rows,
                 const std::function<void(int y0, int rows, const float* data)>& sink);

}  // namespace bixels
