// Rasterising vector boundaries into codes (spec sections 2-3, paper rules 1-3).
//
// Cuts. A sample edge is cut exactly when the input boundaries separate its two samples:
// an open polyline separates every edge it crosses, however many times; a closed loop
// (last point repeating the first) the edges whose samples lie on different sides of it,
// that is, those it crosses an odd number of times. So a loop bulging over an edge and
// back leaves it intact, and a tiny loop enclosing no sample cuts nothing and is dropped.
// Where several crossings share one cut edge (a polyline crossing it twice, two polylines
// crossing it) they share its one segment: the pieces merge, and the report counts them.
// Positions are exact except for a fixed tie rule: a boundary lying exactly on a sample
// row or column counts as lying infinitesimally below or right of it, so a polyline that
// passes exactly through a sample point goes through the tile it would enter first when
// moved that way. Crossings are taken in the order they happen along each polyline, so the
// tiles it visits are always 4-adjacent.
//
// Points. Each tile with a cut side holds one point, chosen from what passes through it,
// first match wins: where pieces meet or cross (a junction), where a polyline ends, the
// sharpest corner (a vertex turning by more than corner_angle); these are rounded to the
// nearest point of the tile's 2^p x 2^p grid. Otherwise the target is the middle of the (longest)
// piece or, where the boundary leaves the tile grid, its exit (the stored boundary can only
// leave perpendicular to the grid's edge), moved to the polyline vertex inside the tile
// nearest it if there is one; the point is the grid point near the target lying closest
// to the pieces (searched in a few grid steps around the target's nearest point on them,
// however fine the grid), so a polyline through grid points comes back exactly. A second
// pass moves such free points by up to about 3/8 sample where that brings the stored
// segments around the tile closer to the input (chords of a curve otherwise all cut
// inside it); not those of tiles where two or more boundaries cut all four sides, whose
// shared point no move mends.
#pragma once

#include <cstdint>
#include <vector>

#include "bixels/code_grid.hpp"
#include "bixels/polyline.hpp"

namespace bixels {

struct RasterizeOptions {
    // Point bits of the codes (spec section 2a, 3 to 7): boundary points on a 2^p grid per
    // sample; 3 is the paper's byte. The default for every new boundary (SVG, polylines,
    // labels, masks), chosen by benchmarks/bench_quality.py: at 40x, 6 bits put edges more
    // than 4 dB closer (edge-band PSNR) than 3 on every scene measured, for files about 5%
    // larger.
    int point_bits = 6;
    // Vertices turning by more than this (radians) are corners: the tile keeps them.
    double corner_angle = 0.5235987755982988;  // 30 degrees
    // Threads to work on (0: all cores); the output is the same for any number.
    int threads = 0;
    // Work limit: tile sides the polylines may cross, counted from each segment's ends
    // (inside the image) before anything is rasterised; more are refused. Each crossing
    // costs about 300 bytes and 1-7 microseconds, however many cross one edge: the default
    // (about 3 GB and a minute at most) takes tens of thousands of shapes over a 4k image.
    long long max_crossings = 10'000'000;
};

struct RasterReport {
    long long tiles_used = 0;       // tiles holding a boundary point
    long long junctions = 0;        // tiles with three or four cut sides
    long long cut_edges = 0;        // sample edges cut
    long long merged_pieces = 0;    // crossings beyond one per cut edge, and loops' even crossings
    long long dropped_loops = 0;    // closed loops cutting no edge (enclosing no sample, or all)
    long long uncut_polylines = 0;  // polylines crossing no sample edge (inside one tile or outside)
    long long repeated_polylines = 0;  // polylines given before (the same points, or a loop's from another start or way round): dropped
    // Largest distance, in sample units (pixels), between the kept input boundaries inside
    // the tile grid and the stored segments, both ways (a symmetric Hausdorff distance,
    // measured on points at most 1/32 apart, or further apart on inputs so enormous or
    // tangled that this would take more than a few seconds).
    double max_distance = 0;
};

struct Rasterized {
    int width = 0, height = 0;
    CodeGrid codes;  // in the writers' canonical form
    RasterReport report;
};

// Codes for a width x height image (at least 2 x 2) from polylines in sample coordinates.
// Throws bixels::Error for non-finite coordinates, coordinates over 1e12 pixels from the
// image, or boundaries crossing more than options.max_crossings tile sides.
Rasterized rasterize(const std::vector<Polyline>& boundaries, int width, int height,
                     const RasterizeOptions& options = {});

}  // namespace bixels
