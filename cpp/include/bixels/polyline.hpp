// Vector boundaries: polylines of points in sample coordinates (sample (x, y) sits at the
// point (x, y), y down). A polyline whose last point repeats its first is a closed loop.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace bixels {

struct Point {
    double x = 0, y = 0;
};

inline bool operator==(const Point& a, const Point& b) { return a.x == b.x && a.y == b.y; }
inline bool operator!=(const Point& a, const Point& b) { return !(a == b); }

using Polyline = std::vector<Point>;

// Boundaries farther than this from the image (in samples) are refused: beyond it, double
// precision no longer places a point within a tile.
inline constexpr double kMaxCoordinate = 1e12;
// "1e12", as messages name it.
inline std::string max_coordinate_text() { return "1e" + std::to_string(int(std::log10(kMaxCoordinate) + 0.5)); }

// A loop needs at least three points besides the repeated one to enclose anything, but
// any polyline of three or more points that ends where it starts is treated as closed.
inline bool is_closed(const Polyline& p) { return p.size() >= 3 && p.front() == p.back(); }

}  // namespace bixels
