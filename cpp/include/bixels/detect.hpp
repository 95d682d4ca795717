// Boundaries from plain pixels (detect_boundaries): sub-pixel boundaries of an area-sampled
// image, as polylines that rasterize() accepts.
//
// A pixel's value is the area average of the scene over its square (cameras, renderers),
// so a pixel on a boundary between two colours holds the covered fraction of one of them.
// The detector finds the regions first: pixels whose 3 x 3 block is a plane within the
// noise are smooth, and joined into regions. Every other pixel near two regions is
// unmixed into the fraction of one against the other (their colours extrapolated from
// their nearest smooth pixels). Where that fraction is strictly between 0 and 1 and jumps
// across the block, the boundary through the pixel is the straight line that covers
// exactly that fraction of the pixel with the normal fitting the 3 x 3 block best
// (piecewise-linear interface reconstruction, plic.hpp). The pixels' chords are joined where
// they meet on shared sides, at corners and at junctions, into polylines.
#pragma once

#include <vector>

#include "bixels/polyline.hpp"

namespace bixels {

// The word that asks for detected boundaries wherever boundaries are named by a string
// (make's boundaries, the OpenImageIO plugin's bixel:boundaries attribute).
inline constexpr const char* kDetectBoundaries = "detect";

struct DetectOptions {
    // The least colour difference (largest over the channels) between two regions for a
    // boundary between them: weaker steps are left smooth.
    double contrast = 0.06;
    // Polylines shorter than this, in samples, are dropped (noise, JPEG ringing).
    double min_length = 2.0;
    // The fewest smooth pixels a region needs.
    int min_region = 6;
    int threads = 0;  // 0: all cores
};

struct DetectReport {
    double noise = 0;        // the estimated noise (standard deviation) of the pixels
    int regions = 0;         // smooth regions found
    int edge_pixels = 0;     // pixels given a boundary chord
    int polylines = 0;
    int junctions = 0;       // points where three or more boundaries meet
};

struct Detected {
    std::vector<Polyline> polylines;  // in sample coordinates: pixel (x, y) is centred on (x, y)
    DetectReport report;
};

// Write-into form. pixels: row-major (height, width, channels) floats. Throws bixels::Error
// for sizes or options out of range.
void detect_boundaries(Detected& out, const float* pixels, int width, int height, int channels,
                       const DetectOptions& options = {});
// Result-returning form.
Detected detect_boundaries(const float* pixels, int width, int height, int channels,
                           const DetectOptions& options = {});

}  // namespace bixels
