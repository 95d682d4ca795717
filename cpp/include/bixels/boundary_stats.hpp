// Counts that describe the boundary graph of a code image: what `bixels info` prints, and
// the counts the rasteriser's and the resizer's reports give of the codes they read or
// write, so that the three cannot disagree.
#pragma once

#include <cstdint>

#include "bixels/boundary_graph.hpp"
#include "bixels/code_grid.hpp"
#include "bixels/image.hpp"

namespace bixels {

struct BoundaryStats {
    std::int64_t tiles = 0;            // (W - 1) x (H - 1)
    std::int64_t points = 0;           // tiles holding a boundary point (some side cut)
    std::int64_t segments = 0;         // cut sample edges: one segment crosses each
    std::int64_t junctions = 0;        // points with 3 or 4 segments
    std::int64_t dangling_ends = 0;    // points with one segment
    std::int64_t edge_exits = 0;       // segments leaving the tile grid at the image edge
    std::int64_t closed_loops = 0;     // independent cycles of the graph
    double tile_share() const { return tiles ? double(points) / double(tiles) : 0.0; }
};

// The counts of `graph`, which is boundary_graph(codes).
BoundaryStats boundary_stats(const PointGraph& graph, const CodeGrid& codes);
BoundaryStats boundary_stats(const CodeGrid& codes);
inline BoundaryStats boundary_stats(const Image& img) { return boundary_stats(img.codes()); }

}  // namespace bixels
