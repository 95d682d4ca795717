// Boundaries from plain pixels (detect_boundaries): sub-pixel boundaries of an area-sampled
// image, as polylines that rasterize() accepts.
//
// A pixel's value is the area average of the scene over its square (cameras, renderers),
// so a pixel on a boundary between two colours holds the covered fraction of one of them.
// The detector finds the regions first: a pixel is smooth when its 3 x 3 block lies on a
// gently sloped plane within the noise (estimated from the quietest quarter of the
// pixels), and smooth neighbours whose planes agree join into regions. Every other pixel is
// unmixed against two colours: those of two regions nearby (each extrapolated from its
// smooth pixels' planes over the 9 x 9 block; regions are looked for in the 5 x 5 block, or
// the 9 x 9 where none is there, as in small print); else, for a side too thin for smooth
// pixels of its own (a stroke, a dot), the colour of a uniform region elsewhere or that of
// the pixel nearby farthest from the one region there. Where the fraction lies clearly
// between 0 and 1 and jumps across the block, the boundary through the pixel is the
// straight line that covers exactly that fraction of the pixel, with the normal fitting
// the 3 x 3 block best (piecewise-linear interface reconstruction, plic.hpp); in noisy
// pixels, the line fitting the whole block; in clean pixels of a stroke with both sides
// in the block, the band that fits it, whose sides give the pixel two chords. The pixels'
// chords are joined
// where their ends meet, dangling ends facing each other across a corner at their lines'
// crossing, into polylines; short ones are dropped. Along tight curves in clean pixels the
// polylines are the curves their chords imply (boundaries/curve_through.hpp), a few points
// a pixel.
//
// Known gaps: JPEG input (block edges and ringing are taken for boundaries), junctions
// (the arms of a T are found, their meeting point is not always joined), aliased input
// (a step exactly on pixel sides leaves no fraction to read).
#pragma once

#include <vector>

#include "bixels/image.hpp"
#include "bixels/polyline.hpp"
#include "bixels/rasterize.hpp"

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

// What boundaries named kDetectBoundaries are: those detected in the image's samples,
// rasterised with raster_options (whose threads the detection uses too).
Rasterized rasterize_detected(const Image& pixels, const RasterizeOptions& raster_options,
                              DetectOptions options = {});

}  // namespace bixels
