// Resizing a bixel image into a bixel image on a new sample grid (paper section 4.2):
// warp_bixels (resample.hpp) through AffineMap::resize. New sample X sits at source
// (X + 0.5) / s - 0.5 on each axis (spec section 1, as OpenImageIO's resize), so
// enlarging evaluates the source region by region at the new positions and reducing
// averages each new sample's footprint on its own side of the boundaries.
#pragma once

#include "bixels/image.hpp"
#include "bixels/resample.hpp"

namespace bixels {

// Size of a resize by (scale_x, scale_y): round(W * scale_x) x round(H * scale_y), halves
// up. Throws bixels::Error for scales that are not positive and finite, and for results
// under 2 x 2 or too large to address.
void resize_size(const Image& src, double scale_x, double scale_y, int& width, int& height);

// Write-into form: resizes src to dst's size (at least 2 x 2); the scale on each axis is
// dst size / src size.
void resize(Image& dst, const Image& src, const ResampleOptions& options = {}, ResizeReport* report = nullptr);

// Result-returning forms: by scale factors, or to a width x height grid.
Image resize(const Image& src, double scale_x, double scale_y, const ResampleOptions& options = {},
             ResizeReport* report = nullptr);
Image resize_to(const Image& src, int width, int height, const ResampleOptions& options = {},
                ResizeReport* report = nullptr);

}  // namespace bixels
