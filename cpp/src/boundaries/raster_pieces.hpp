// Internal to rasterising (rasterize.cpp walks polylines into these, point_placement.cpp
// places points from them): the pieces of input boundary inside each tile, and the plane
// geometry both use.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "bixels/polyline.hpp"

namespace bixels::raster {

// Markers in PiecePoint::turn for points that are not interior vertices.
inline constexpr double kCrossingPoint = -1.0;
inline constexpr double kEndPoint = -2.0;

// Plain square roots: std::hypot's care against overflow costs much and is not needed for
// the coordinates rasterize accepts (at most 1e12).
inline double dist(Point a, Point b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)); }

inline double dist2_to_segment(Point p, Point a, Point b) {
    const double vx = b.x - a.x, vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    double t = len2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double dx = p.x - (a.x + t * vx), dy = p.y - (a.y + t * vy);
    return dx * dx + dy * dy;
}

inline double dist_to_segment(Point p, Point a, Point b) { return std::sqrt(dist2_to_segment(p, a, b)); }

inline Point lerp(Point p, Point q, double t) {
    if (t == 0.0) return p;
    if (t == 1.0) return q;
    return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
}

struct PiecePoint {
    Point p;
    double turn;  // >= 0 at an interior vertex, else kCrossingPoint or kEndPoint
};

// One visit of a polyline to a tile: its points from entry to exit, clipped to the tile.
inline constexpr std::uint64_t kNoEdge = ~std::uint64_t(0);

struct Piece {
    long long tile;  // ty * (width - 1) + tx, or -1 once merged away
    std::size_t begin, end;  // range in the walk's points
    std::size_t line;        // which polyline
    std::uint64_t exit_edge = kNoEdge;  // the edge it leaves the tile by
};

}  // namespace bixels::raster
