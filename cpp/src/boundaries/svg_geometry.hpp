// The geometry side of reading SVG boundaries (svg_reader.cpp): a shape's segments (lines,
// Bezier curves, elliptical arcs) and their flattening into polylines within a tolerance,
// under the work limits of bixels/svg_reader.hpp (SvgLimits).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bixels/polyline.hpp"

namespace bixels::svg {

inline constexpr double kPi = 3.141592653589793;

// How the SvgLimits field named `field` is raised, for the end of a message saying it was
// exceeded (every part of the reader says it the same way).
inline std::string raise_limit(const char* field) {
    return std::string("; raise SvgLimits::") + field + " (" + field + "= in Python) to read it";
}

struct Matrix {
    double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;  // x' = a x + c y + e, y' = b x + d y + f

    Point operator()(Point p) const { return {p.x * a + p.y * c + e, p.x * b + p.y * d + f}; }
    Point linear(Point v) const { return {v.x * a + v.y * c, v.x * b + v.y * d}; }
    Matrix then_local(const Matrix& m) const {  // this * m: m applies first
        return {a * m.a + c * m.b, b * m.a + d * m.b, a * m.c + c * m.d,
                b * m.c + d * m.d, a * m.e + c * m.f + e, b * m.e + d * m.f + f};
    }
};

// An elliptical arc in centre form, in the shape's own coordinates.
struct Arc {
    Point center;
    double rx = 0, ry = 0, rotation = 0, start_angle = 0, sweep = 0;

    Point at(double t) const {
        const double cr = std::cos(rotation), sr = std::sin(rotation), ct = std::cos(t), st = std::sin(t);
        return {center.x + rx * ct * cr - ry * st * sr, center.y + rx * ct * sr + ry * st * cr};
    }
};

struct Segment {
    enum Kind { Move, Line, Quadratic, Cubic, EllipticalArc, Close } kind;
    std::array<Point, 4> points{};  // start, then the controls and the end (Move, Line: [0] is the end)
    Arc arc{};                      // EllipticalArc: points[0] start, points[1] end
};

// SVG's endpoint arc parameters to centre form (SVG 1.1 F.6.5, radii scaled up as F.6.6).
// Null for an arc that is a straight line (a zero radius).
std::optional<Arc> center_arc(Point p1, Point p2, double rx, double ry, double rotation_degrees, bool large,
                              bool sweep);

// A shape's polylines from its segments, transformed by m, curves within tol of their
// chords; refused beyond max_points points.
std::vector<Polyline> shape_polylines(const std::vector<Segment>& segments, const Matrix& m, double tol,
                                      std::size_t max_points);

}  // namespace bixels::svg
