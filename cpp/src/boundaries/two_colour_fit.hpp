// The local scene refine_boundaries fits near a boundary point: two flat colours on either
// side of a short chain of boundary points, each pixel the exact area average of them over
// its square. Allocation-free: a chain has a few points, its side polygon a few more.
#pragma once

#include <array>

#include "bixels/polyline.hpp"

namespace bixels::refinement {

inline constexpr int kMaxChain = 9;            // points in a local chain
inline constexpr int kArcPoints = 6;                       // segments of the arc closing a side
inline constexpr int kMaxSide = kMaxChain + kArcPoints + 3;  // its side polygon's corners
inline constexpr int kMaxPixels = 160;          // pixels in one fit

// The region on one side of a chain, closed far enough out to cover every pixel within
// `reach` of the chain: the chain, continued straight past both ends, then closed by an
// arc on its left, the side of (d.y, -d.x) for its direction d (x right, y down).
struct SidePolygon {
    std::array<Point, kMaxSide> corners;
    int count = 0;
    double orientation = 1;  // the sign of the polygon's signed area
};
SidePolygon side_polygon(const Point* chain, int count, double reach);

// Area of the pixel square centred on (cx, cy) inside the polygon, in [0, 1]; NaN for a
// polygon winding in and out of the square too often to clip (no fit then).
double covered_area(const SidePolygon& side, double cx, double cy);

// Pixels = a * c1 + (1 - a) * c2 per channel, by least squares under the Huber loss with
// threshold `delta` on each pixel's residual length (over the channels; delta <= 0: plain
// least squares).
struct TwoColourFit {
    bool ok = false;      // false: the areas do not tell the two colours apart
    double loss = 0;      // sum of the Huber losses, times 2 (so the sum of squares inliers)
    double contrast = 0;  // |c1 - c2|, the colours' difference over the channels
};
TwoColourFit fit_two_colours(const double* area, const float* const* values, int count, int channels,
                             double delta);

// 2 * Huber(r) for a residual of length r: r^2 within delta, linear beyond.
inline double huber2(double r, double delta) {
    return delta <= 0 || r <= delta ? r * r : delta * (2.0 * r - delta);
}

}  // namespace bixels::refinement
