#include "boundaries/curve_through.hpp"

#include <cmath>
#include <vector>

#include "boundaries/corners.hpp"

namespace bixels::curves {

namespace {

// A vertex is pulled in by this share of its segments' sagitta. The secants of an exact
// circle put it 0.5 out; the curvature read from three vertices, each a little off, runs
// high, and more pulled small print's strokes too thin.
constexpr double kPull = 0.3;
constexpr double kMaxSegment = 2.0;  // px: segments on a curve are this short (detection's about 1)

Point catmull_rom(Point p0, Point p1, Point p2, Point p3, double t) {
    const double t2 = t * t, t3 = t2 * t;
    const auto c = [&](double a0, double a1, double a2, double a3) {
        return 0.5 * (2 * a1 + (a2 - a0) * t + (2 * a0 - 5 * a1 + 4 * a2 - a3) * t2 + (3 * a1 - a0 - 3 * a2 + a3) * t3);
    };
    return {c(p0.x, p1.x, p2.x, p3.x), c(p0.y, p1.y, p2.y, p3.y)};
}

}  // namespace

Polyline through_curve(const Polyline& line, const std::function<bool(Point)>& fixed) {
    const bool closed = line.size() > 3 && line.front() == line.back();
    const int n = int(line.size()) - (closed ? 1 : 0);  // distinct points
    if (n < 3) return line;
    const auto at = [&](int k) { return closed ? (k % n + n) % n : k; };
    // Each vertex's signed curvature (of the circle through it and its neighbours), or 0
    // where it is no curve's.
    std::vector<double> curvature(std::size_t(n), 0.0);
    std::vector<char> smooth(std::size_t(n), 0);  // neither an end, `fixed`, nor a corner
    std::vector<Point> pulled(line.begin(), line.begin() + n);
    for (int k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k) {
        const Point a = line[std::size_t(at(k - 1))], v = line[std::size_t(k)], b = line[std::size_t(at(k + 1))];
        if (fixed(v)) continue;
        const Point u{v.x - a.x, v.y - a.y}, w{b.x - v.x, b.y - v.y};
        const double lu = std::hypot(u.x, u.y), lw = std::hypot(w.x, w.y), chord = std::hypot(b.x - a.x, b.y - a.y);
        // Between long segments (a side given far beyond the image) three points tell no curve.
        if (!(lu > 1e-9 && lw > 1e-9 && chord > 1e-9) || lu > kMaxSegment || lw > kMaxSegment) continue;
        if (corners::turns({u.x / lu, u.y / lu}, {-w.x / lw, -w.y / lw})) continue;
        smooth[std::size_t(k)] = 1;
        const double k_signed = 2 * (u.x * w.y - u.y * w.x) / (lu * lw * chord);
        if (!(std::abs(k_signed) * kMaxRadius > 1)) continue;
        curvature[std::size_t(k)] = k_signed;
        // In along the normal towards the centre (left of the way for a left turn).
        Point t{u.x / lu + w.x / lw, u.y / lu + w.y / lw};
        const double lt = std::hypot(t.x, t.y);
        const double sagitta = 0.5 * (lu * lu + lw * lw) * std::abs(k_signed) / 8;
        const double side = k_signed > 0 ? 1.0 : -1.0;
        pulled[std::size_t(k)] = {v.x - side * kPull * sagitta * t.y / lt, v.y + side * kPull * sagitta * t.x / lt};
    }
    Polyline out{pulled[0]};
    const int segments = closed ? n : n - 1;
    for (int k = 0; k < segments; ++k) {
        const int i1 = k, i2 = at(k + 1);
        const Point p1 = pulled[std::size_t(i1)], p2 = pulled[std::size_t(i2)];
        const bool on_curve1 = curvature[std::size_t(i1)] != 0, on_curve2 = curvature[std::size_t(i2)] != 0;
        if (on_curve1 || on_curve2) {
            // Through the neighbours beyond, but not past an end or a corner: there the
            // curve runs on straight (the neighbour mirrored).
            const bool before = smooth[std::size_t(i1)] && (closed || k > 0);
            const bool after = smooth[std::size_t(i2)] && (closed || k + 2 < n);
            const Point p0 = before ? pulled[std::size_t(at(k - 1))] : Point{2 * p1.x - p2.x, 2 * p1.y - p2.y};
            const Point p3 = after ? pulled[std::size_t(at(k + 2))] : Point{2 * p2.x - p1.x, 2 * p2.y - p1.y};
            for (int j = 1; j < kPieces; ++j) out.push_back(catmull_rom(p0, p1, p2, p3, double(j) / kPieces));
        }
        out.push_back(p2);
    }
    return out;
}

}  // namespace bixels::curves
