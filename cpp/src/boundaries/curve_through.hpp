// Detected boundaries as the curves their chords imply. Each edge pixel's chord matches its
// area, so along a curve the polyline's vertices lie outside the curve (on a disc of radius
// 4, by half its sagitta: 0.020 px) and its chords' middles inside. Rasterising fits tile
// points to what it is given; given that polygon, it fits the polygon's corners, not the
// curve. So where a polyline bends on a small radius, its vertices are pulled in towards
// the curve and it is drawn as the curve through them.
#pragma once

#include <functional>

#include "bixels/polyline.hpp"

namespace bixels::curves {

inline constexpr double kMaxRadius = 8.0;  // px: vertices bending on a radius under this are on a curve
inline constexpr int kPieces = 4;          // segments drawn for each polyline segment on a curve
// Curves only through pixels erring by at most one 8-bit level: in noise or JPEG's, three
// vertices' circle is the errors' (JPEG: 0.0403 -> 0.0408 px off).
inline constexpr double kMaxError = 1.0 / 255;

// The polyline with each vertex on a curve (not an end, not `fixed`, not turning 30 degrees
// or more, its neighbours' circle under kMaxRadius) pulled in towards that circle's centre,
// and its segments on curves drawn as a Catmull-Rom curve through the vertices. A closed
// line (front == back) is taken round.
Polyline through_curve(const Polyline& line, const std::function<bool(Point)>& fixed);

}  // namespace bixels::curves
