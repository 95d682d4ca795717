// Resampling a bixel image into a new bixel image through a coordinate map (paper section
// 4.2, Figure 9): warping, of which resizing (resize.hpp) is the affine special case.
//
// Samples. Destination sample X shows the source at inverse(X). (The new image keeps the
// source's display model. Under the model Area, making the new samples from the source's
// display over the new grid instead, as make does, was tried: 1.4-4 dB further from the
// source's enlarged display on the benchmark scenes and 5x slower, as the rasterised
// boundaries of the new grid leave that system less well posed.) Where the map enlarges,
// that is the source evaluated there, region by region. Where it shrinks (a column of the
// inverse map's local Jacobian longer than one source sample), the sample is the average
// of the source over its footprint, the parallelogram J . [-1/2, 1/2]^2 around inverse(X),
// taken at a grid of supersamples, keeping only those in the same source region as
// inverse(X) itself, so that no value mixes across a boundary. Source regions are the
// connected components of source samples over intact sample edges; a tile region belongs
// to the component of its corners.
//
// Boundaries. The source boundary graph (boundary_graph.hpp) is mapped through the forward
// map and rasterised again (rasterize.hpp), which places one point in every tile the
// boundaries now cross: many source points falling into one tile merge there, crossings of
// one edge share its cut. Before that, the boundaries of source regions that no
// destination sample falls in and that lie inside one other region (islands) are dropped:
// the smaller grid cannot hold them. Vanished regions between two or more others keep
// their boundaries, which the rasteriser merges where they now cut the same edges. Under
// a map that is not affine, boundary segments are subdivided until each maps to at most
// densify_step destination samples. With no forward map, it is recovered from the
// inverse by Newton's method on each boundary point (finite-difference Jacobian), seeded
// from the destination sample whose source position is nearest.
#pragma once

#include "bixels/coordinate_map.hpp"
#include "bixels/image.hpp"
#include "bixels/rasterize.hpp"

namespace bixels {

struct ResampleOptions {
    int threads = 0;  // 0: all cores
    // Supersamples per source sample spacing and axis in a shrinking footprint. Even
    // counts make the footprint average of a boundary-free image the exact area average of
    // its bilinear surface on reductions by whole factors (no supersample cell straddles a
    // sample row or column).
    int footprint_density = 2;
    // Largest mapped length, in destination samples, of a boundary segment (non-affine maps).
    double densify_step = 0.25;
    // Point bits of the new codes (spec section 2a): 0 keeps the source's.
    int point_bits = 0;
    RasterizeOptions raster;  // its threads and point bits are replaced by those above
};

// What resampling did to the boundaries and samples.
struct ResizeReport {
    RasterReport raster;                // the rasteriser's counts for the new codes
    long long source_points = 0;        // boundary points of the source (tiles with a cut side)
    long long source_junctions = 0;     // source tiles with three or four cut sides
    long long merged_points = 0;        // source points landing in a destination tile that holds another
    long long vanished_regions = 0;     // source regions no destination sample falls in
    long long dropped_regions = 0;      // of those, islands whose boundaries were dropped
    long long dropped_segments = 0;     // source boundary segments dropped with them
    long long averaged_samples = 0;     // destination samples averaged over a footprint
    long long region_limited_samples = 0;  // of those, footprints reaching into another region
    long long unmapped_points = 0;      // boundary points the maps could not take (NaN), left out
    double max_inverse_residual = 0;    // numerical forward map: largest |inverse(q) - p|, source samples
};

// Write-into form: resamples src into dst, whose size (at least 2 x 2) is kept and whose
// samples, codes and channel names are replaced. `inverse` maps destination sample
// coordinates to source ones; `forward` (may be null) the other way. Maps that are not
// thread_safe() are called from this thread only, in large batches. Throws bixels::Error
// for a source under 2 x 2 or bad options.
void warp_bixels(Image& dst, const Image& src, const CoordinateMap& inverse, const CoordinateMap* forward,
                 const ResampleOptions& options = {}, ResizeReport* report = nullptr);

// Result-returning form: a width x height image.
Image warp_bixels(const Image& src, const CoordinateMap& inverse, const CoordinateMap* forward, int width,
                  int height, const ResampleOptions& options = {}, ResizeReport* report = nullptr);

}  // namespace bixels
