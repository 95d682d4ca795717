#include "boundaries/two_colour_fit.hpp"

#include <algorithm>
#include <cmath>

namespace bixels::refinement {

namespace {

Point unit(double x, double y) {
    const double n = std::hypot(x, y);
    return n > 0 ? Point{x / n, y / n} : Point{1, 0};
}

// Sutherland-Hodgman against one side of the pixel square: keep points with
// sign * (coordinate - limit) <= 0 along axis 0 (x) or 1 (y). The subject may be concave;
// the square is convex, which is all the method needs for the area to be right.
// Returns the points written to `out` (of room for `capacity`), or -1 when they do not fit.
int clip(const Point* in, int n, Point* out, int capacity, int axis, double limit, double sign) {
    const auto inside = [&](const Point& p) { return sign * ((axis == 0 ? p.x : p.y) - limit) <= 0; };
    int m = 0;
    for (int k = 0; k < n; ++k) {
        if (m + 2 > capacity) return -1;
        const Point& a = in[k];
        const Point& b = in[(k + 1) % n];
        const bool ia = inside(a), ib = inside(b);
        if (ia) out[m++] = a;
        if (ia != ib) {
            const double ca = axis == 0 ? a.x : a.y, cb = axis == 0 ? b.x : b.y;
            const double s = (limit - ca) / (cb - ca);
            out[m++] = Point{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)};
        }
    }
    return m;
}

double signed_area(const Point* p, int n) {
    double twice = 0;
    for (int k = 0; k < n; ++k) {
        const Point& a = p[k];
        const Point& b = p[(k + 1) % n];
        twice += a.x * b.y - b.x * a.y;
    }
    return 0.5 * twice;
}

}  // namespace

SidePolygon side_polygon(const Point* chain, int count, double reach) {
    SidePolygon side;
    const Point d0 = unit(chain[1].x - chain[0].x, chain[1].y - chain[0].y);
    const Point d1 = unit(chain[count - 1].x - chain[count - 2].x, chain[count - 1].y - chain[count - 2].y);
    // The chain runs on straight past both ends, out of every pixel square within reach of
    // it; then an arc around the chain's middle closes the polygon on its left, far enough
    // out not to cross the chain however it bends.
    const Point mid = chain[count / 2];
    double extent = 0;
    for (int k = 0; k < count; ++k) extent = std::max(extent, std::hypot(chain[k].x - mid.x, chain[k].y - mid.y));
    const double far = reach + 1.5 + extent;
    const Point e0{chain[0].x - far * d0.x, chain[0].y - far * d0.y};
    const Point e1{chain[count - 1].x + far * d1.x, chain[count - 1].y + far * d1.y};
    side.corners[side.count++] = e0;
    for (int k = 0; k < count; ++k) side.corners[side.count++] = chain[k];
    side.corners[side.count++] = e1;
    const double radius = 2 * (far + extent);
    const double a1 = std::atan2(e1.y - mid.y, e1.x - mid.x), a0 = std::atan2(e0.y - mid.y, e0.x - mid.x);
    // The way round from e1 to e0 that passes the left of the chain's middle.
    const Point dm = unit(chain[std::min(count / 2 + 1, count - 1)].x - chain[std::max(count / 2 - 1, 0)].x,
                          chain[std::min(count / 2 + 1, count - 1)].y - chain[std::max(count / 2 - 1, 0)].y);
    const double left = std::atan2(-dm.x, dm.y);
    const double tau = 2 * std::acos(-1.0);
    const auto ccw = [&](double from, double to) { return std::fmod(std::fmod(to - from, tau) + tau, tau); };
    double sweep = ccw(a1, a0);
    if (ccw(a1, left) > sweep) sweep -= tau;  // clockwise instead
    for (int k = 0; k <= kArcPoints; ++k) {
        const double a = a1 + sweep * k / kArcPoints;
        side.corners[side.count++] = Point{mid.x + radius * std::cos(a), mid.y + radius * std::sin(a)};
    }
    side.orientation = signed_area(side.corners.data(), side.count) < 0 ? -1.0 : 1.0;
    return side;
}

double covered_area(const SidePolygon& side, double cx, double cy) {
    // A clip adds a point for each run of corners beyond the square's side: a few for the
    // gently turning chains refinement fits; a polygon that needs more gives no area (NaN).
    constexpr int kRoom = 2 * kMaxSide;
    std::array<Point, kRoom> a, b;
    int n = clip(side.corners.data(), side.count, a.data(), kRoom, 0, cx + 0.5, 1);
    if (n >= 0) n = clip(a.data(), n, b.data(), kRoom, 0, cx - 0.5, -1);
    if (n >= 0) n = clip(b.data(), n, a.data(), kRoom, 1, cy + 0.5, 1);
    if (n >= 0) n = clip(a.data(), n, b.data(), kRoom, 1, cy - 0.5, -1);
    if (n < 0) return std::nan("");
    if (n < 3) return 0;
    const double area = side.orientation * signed_area(b.data(), n);
    return area < 0 ? 0 : (area > 1 ? 1 : area);
}

TwoColourFit fit_two_colours(const double* area, const float* const* values, int count, int channels,
                             double delta) {
    TwoColourFit fit;
    std::array<double, kMaxPixels> weight, squared;
    for (int i = 0; i < count; ++i) weight[std::size_t(i)] = 1;
    // Iteratively reweighted least squares; plain least squares needs one round.
    const int rounds = delta > 0 ? 4 : 1;
    for (int round = 0; round < rounds; ++round) {
        double saa = 0, sab = 0, sbb = 0;
        for (int i = 0; i < count; ++i) {
            const double a = area[i], b = 1 - a, w = weight[std::size_t(i)];
            saa += w * a * a;
            sab += w * a * b;
            sbb += w * b * b;
            squared[std::size_t(i)] = 0;
        }
        const double det = saa * sbb - sab * sab;
        if (!(det > 1e-3 * saa * sbb) || !(saa > 0) || !(sbb > 0)) return TwoColourFit{};
        fit.contrast = 0;
        for (int c = 0; c < channels; ++c) {
            double ra = 0, rb = 0;
            for (int i = 0; i < count; ++i) {
                const double w = weight[std::size_t(i)], v = values[i][c];
                ra += w * area[i] * v;
                rb += w * (1 - area[i]) * v;
            }
            const double c1 = (sbb * ra - sab * rb) / det, c2 = (saa * rb - sab * ra) / det;
            fit.contrast += (c1 - c2) * (c1 - c2);
            for (int i = 0; i < count; ++i) {
                const double r = values[i][c] - (area[i] * c1 + (1 - area[i]) * c2);
                squared[std::size_t(i)] += r * r;
            }
        }
        for (int i = 0; i < count; ++i)  // (the root only for outliers: the hot loop of refinement)
            weight[std::size_t(i)] = delta > 0 && squared[std::size_t(i)] > delta * delta
                                         ? delta / std::sqrt(squared[std::size_t(i)])
                                         : 1.0;
    }
    fit.ok = true;
    fit.contrast = std::sqrt(fit.contrast);
    fit.loss = 0;
    for (int i = 0; i < count; ++i) fit.loss += huber2(std::sqrt(squared[std::size_t(i)]), delta);
    return fit;
}

}  // namespace bixels::refinement
