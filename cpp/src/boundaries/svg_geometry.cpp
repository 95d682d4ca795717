#include "boundaries/svg_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "bixels/error.hpp"

namespace bixels::svg {

namespace {

double length(Point v) { return std::hypot(v.x, v.y); }
Point operator-(Point p, Point q) { return {p.x - q.x, p.y - q.y}; }
Point operator+(Point p, Point q) { return {p.x + q.x, p.y + q.y}; }
Point operator*(double s, Point p) { return {s * p.x, s * p.y}; }
double dot(Point p, Point q) { return p.x * q.x + p.y * q.y; }

// The curve lies in its control points' hull, so once those lie within tol of the chord,
// so does the curve.
void halve(const Point* control, int n, double tol, Polyline& out, int depth) {
    const Point p0 = control[0], pn = control[n - 1], chord = pn - p0;
    const double length2 = dot(chord, chord);
    double worst = 0;
    for (int k = 1; k < n - 1; ++k) {
        const double t = length2 == 0 ? 0.0 : std::min(1.0, std::max(0.0, dot(control[k] - p0, chord) / length2));
        worst = std::max(worst, length(control[k] - (p0 + t * chord)));
    }
    if (worst <= tol || depth >= 40) {
        out.push_back(pn);
        return;
    }
    // de Casteljau at t = 1/2
    std::array<Point, 4> left{}, right{}, level{};
    std::copy(control, control + n, level.begin());
    left[0] = control[0];
    right[0] = control[n - 1];
    for (int m = n; m > 1; --m) {
        for (int k = 0; k < m - 1; ++k) level[k] = 0.5 * (level[k] + level[k + 1]);
        left[n - m + 1] = level[0];
        right[n - m + 1] = level[m - 2];
    }
    std::reverse(right.begin(), right.begin() + n);
    halve(left.data(), n, tol, out, depth + 1);
    halve(right.data(), n, tol, out, depth + 1);
}

void flatten_bezier(const Point* control, int n, double tol, std::size_t max_points, Polyline& out) {
    for (int k = 0; k < n; ++k)
        if (!std::isfinite(control[k].x) || !std::isfinite(control[k].y))
            throw Error("curve control points are not finite numbers");
    // Uniform steps of 1/m would do with m^2 >= max|B''| / (8 tol); halving needs no more.
    const int degree = n - 1;
    double bend = 0;
    for (int k = 0; k + 2 < n; ++k)
        bend = std::max(bend, length(control[k] - 2.0 * control[k + 1] + control[k + 2]));
    if (std::sqrt(degree * (degree - 1) * bend / (8 * tol)) > double(max_points))
        throw Error("a curve needs more than the limit of " + std::to_string(max_points) + " points to flatten" +
                    raise_limit("max_points"));
    halve(control, n, tol, out, 0);
}

// The arc in the image is a unit circle's arc through the linear map A = [u v] (its axis
// vectors through m), and the curve's distance from a chord is A applied to the circle's,
// at most A's largest singular value r times it: the step bound of a circle of radius r
// holds. (r is the transformed ellipse's larger semi-axis; under a skew it exceeds |u| and |v|.)
void flatten_arc(const Arc& arc, const Matrix& m, Point end, double tol, std::size_t max_points, Polyline& out) {
    const Point axis_x{std::cos(arc.rotation), std::sin(arc.rotation)}, axis_y{-axis_x.y, axis_x.x};
    Point u = m.linear(arc.rx * axis_x), v = m.linear(arc.ry * axis_y);
    const double scale = std::max(length(u), length(v));  // to square without overflow
    if (scale > 0 && std::isfinite(scale)) {
        u = (1 / scale) * u;
        v = (1 / scale) * v;
    }
    const double uu = dot(u, u), vv = dot(v, v), uv = dot(u, v);
    const double r = scale * std::sqrt((uu + vv + std::hypot(uu - vv, 2 * uv)) / 2);
    if (!std::isfinite(r) || !std::isfinite(arc.sweep))
        throw Error("an arc's radii or angles are not finite numbers");
    if (r <= tol || arc.sweep == 0) {
        out.push_back(end);
        return;
    }
    const double step = 2 * std::acos(std::max(-1.0, 1 - tol / r));
    const double steps = std::max(1.0, std::ceil(std::abs(arc.sweep) / step));
    if (steps > double(max_points)) {
        std::ostringstream radius;
        radius << r;
        throw Error("an arc of radius " + radius.str() + " needs more than the limit of " +
                    std::to_string(max_points) + " points" + raise_limit("max_points"));
    }
    const long n = long(steps);
    for (long k = 1; k < n; ++k) out.push_back(m(arc.at(arc.start_angle + arc.sweep * (double(k) / double(n)))));
    out.push_back(end);  // exactly the end point, not a rounded one
}

}  // namespace

std::optional<Arc> center_arc(Point p1, Point p2, double rx, double ry, double rotation_degrees, bool large,
                              bool sweep) {
    rx = std::abs(rx);
    ry = std::abs(ry);
    if (rx == 0 || ry == 0) return std::nullopt;
    Arc arc;
    arc.rotation = rotation_degrees * kPi / 180;
    const double cr = std::cos(arc.rotation), sr = std::sin(arc.rotation);
    const double dx = (p1.x - p2.x) / 2, dy = (p1.y - p2.y) / 2;
    const double x1 = cr * dx + sr * dy, y1 = -sr * dx + cr * dy;
    // Scale-free form of F.6.5/F.6.6: X, Y are the half-chord in radius units, so nothing is
    // squared at the radii's scale (radii of 1e-300 would square to 0 and lambda to inf).
    const double X = x1 / rx, Y = y1 / ry;
    const double lambda = X * X + Y * Y;
    double cx1 = 0, cy1 = 0;  // the centre is the chord's midpoint when the radii are scaled up
    if (lambda > 1) {
        // rx * sqrt(lambda), ry * sqrt(lambda) without overflow (F.6.6)
        const double sx = std::hypot(x1, y1 * (rx / ry)), sy = std::hypot(x1 * (ry / rx), y1);
        rx = sx;
        ry = sy;
    } else if (lambda > 0) {
        const double coef = (large != sweep ? 1 : -1) * std::sqrt(std::max(0.0, (1 - lambda) / lambda));
        cx1 = coef * rx * Y;
        cy1 = -coef * ry * X;
    }
    arc.center = {cr * cx1 - sr * cy1 + (p1.x + p2.x) / 2, sr * cx1 + cr * cy1 + (p1.y + p2.y) / 2};
    arc.rx = rx;
    arc.ry = ry;
    arc.start_angle = std::atan2((y1 - cy1) / ry, (x1 - cx1) / rx);
    double delta = std::atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx) - arc.start_angle;
    if (sweep && delta < 0) delta += 2 * kPi;
    if (!sweep && delta > 0) delta -= 2 * kPi;
    arc.sweep = p1 == p2 ? 0.0 : delta;
    return arc;
}

std::vector<Polyline> shape_polylines(const std::vector<Segment>& segments, const Matrix& m, double tol,
                                      std::size_t max_points) {
    std::vector<Polyline> lines;
    Polyline current;
    std::optional<Point> start;
    std::size_t finished = 0;
    const auto finish = [&] {
        if (current.size() > 1) {
            finished += current.size();
            lines.push_back(std::move(current));
        }
        current.clear();
    };
    for (const Segment& seg : segments) {
        if (finished + current.size() > max_points)
            throw Error("the shape flattens to more than the limit of " + std::to_string(max_points) + " points" +
                        raise_limit("max_points"));
        if (seg.kind == Segment::Move) {
            finish();
            current = {m(seg.points[0])};
            start = current[0];
            continue;
        }
        if (current.empty()) current = {start ? *start : m(seg.points[0])};  // resumes after a close
        switch (seg.kind) {
        case Segment::Close:
            if (start && current.back() != *start) current.push_back(*start);
            finish();
            break;
        case Segment::Line: current.push_back(m(seg.points[0])); break;
        case Segment::Quadratic:
        case Segment::Cubic: {
            const int n = seg.kind == Segment::Quadratic ? 3 : 4;
            std::array<Point, 4> control{};
            for (int k = 0; k < n; ++k) control[k] = m(seg.points[k]);
            flatten_bezier(control.data(), n, tol, max_points, current);
            break;
        }
        case Segment::EllipticalArc: flatten_arc(seg.arc, m, m(seg.points[1]), tol, max_points, current); break;
        case Segment::Move: break;
        }
    }
    finish();
    return lines;
}

}  // namespace bixels::svg
