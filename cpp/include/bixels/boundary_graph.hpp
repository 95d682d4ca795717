// The boundary graph of a bixel image as polylines (spec section 3), and the chaining of
// any graph of points into polylines that it and the label-map contours share.
#pragma once

#include <utility>
#include <vector>

#include "bixels/code_grid.hpp"
#include "bixels/image.hpp"
#include "bixels/polyline.hpp"

namespace bixels {

// An undirected graph drawn in the plane: nodes are points, edges join two of them.
struct PointGraph {
    std::vector<Point> nodes;
    std::vector<std::pair<int, int>> edges;
};

// The graph's edges as polylines: chains between nodes that are not on exactly two edges
// (ends and junctions), then the remaining cycles as closed loops (first point repeated).
// Deterministic: chains start at the lowest-numbered end or junction first.
std::vector<Polyline> chain_polylines(const PointGraph& graph);

// The boundary graph of an image: one node per boundary point, one edge per cut tile side.
// A cut side on the edge of the tile grid leaves its point perpendicular to the side (spec
// section 3); that exit is drawn on to the image's outer edge, half a sample beyond the
// outermost samples, so that rasterising the polylines cuts the same side again.
// The one stored boundary graph: the rasteriser's report, the resizer and BoundaryStats
// all read it. Tiles' points come first, in row-major tile order, then the exits.
PointGraph boundary_graph(const CodeGrid& codes);
inline PointGraph boundary_graph(const Image& img) { return boundary_graph(img.codes()); }
std::vector<Polyline> boundary_polylines(const Image& img);

}  // namespace bixels
