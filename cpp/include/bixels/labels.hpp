// Codes from label maps and soft masks: their boundaries found as contours (marching
// squares), then rasterised as vector boundaries (rasterize.hpp).
//
// A map or mask may have `factor` times the sample resolution on both axes: its pixel
// (i, j) then sits at sample coordinate ((i + 0.5) / factor - 0.5, (j + 0.5) / factor - 0.5),
// so the contours keep their sub-pixel positions when scaled down. At factor 1 its pixels
// are the samples. Contours reaching the map's edge run on to the image's outer edge.
#pragma once

#include <cstdint>
#include <vector>

#include "bixels/polyline.hpp"
#include "bixels/rasterize.hpp"

namespace bixels {

// Boundaries between different labels of a row-major map (map_width x map_height): they
// cross each pair of 4-neighbour pixels with different labels midway, run straight across
// a cell of four pixels where they cross two of its sides, and meet at the cell's centre
// where three or four labels meet. From a finer map (factor > 1) they are smoothed a little
// (ends and junctions fixed) to take out the staircase of its pixels.
std::vector<Polyline> label_contours(const std::int64_t* labels, int map_width, int map_height, int factor);

// The level a soft mask's boundaries follow unless told otherwise: half coverage.
inline constexpr double kMaskLevel = 0.5;

// The level iso-contours of a soft mask (alpha), linearly interpolated along pixel pairs;
// a pixel is inside when its value is >= level. Saddle cells follow their centre's mean.
std::vector<Polyline> mask_contours(const double* alpha, int map_width, int map_height, int factor,
                                    double level);

// Codes for the (map_width / factor) x (map_height / factor) samples. The sizes must be whole
// multiples of factor, giving at least 2 x 2 samples; mask values must not be NaN.
Rasterized codes_from_labels(const std::int64_t* labels, int map_width, int map_height, int factor,
                             const RasterizeOptions& options = {});
Rasterized codes_from_mask(const double* alpha, int map_width, int map_height, int factor, double level,
                           const RasterizeOptions& options = {});

}  // namespace bixels
