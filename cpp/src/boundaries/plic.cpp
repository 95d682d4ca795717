#include "boundaries/plic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bixels::plic {

double area_below(double alpha, double nx, double ny) {
    const double m1 = std::min(nx, ny), m2 = std::max(nx, ny);
    alpha = std::clamp(alpha, 0.0, 1.0);
    if (m1 <= 0.0) return alpha;  // the line is parallel to a side
    const double p = 2.0 * m1 * m2;
    if (alpha < m1) return alpha * alpha / p;  // a corner triangle
    if (alpha <= m2) return (alpha - 0.5 * m1) / m2;  // a trapezoid
    return 1.0 - (1.0 - alpha) * (1.0 - alpha) / p;
}

double offset_of_area(double area, double nx, double ny) {
    const double m1 = std::min(nx, ny), m2 = std::max(nx, ny);
    area = std::clamp(area, 0.0, 1.0);
    if (m1 <= 0.0) return area;
    const double corner = m1 / (2.0 * m2);  // the area where the corner triangle ends
    if (area < corner) return std::sqrt(2.0 * m1 * m2 * area);
    if (area <= 1.0 - corner) return area * m2 + 0.5 * m1;
    return 1.0 - std::sqrt(2.0 * m1 * m2 * (1.0 - area));
}

namespace {

// The line with normal (nx, ny) through the centre pixel with its exact area, and its
// misfit over the block; false for a degenerate normal.
bool try_normal(const double block[9], double nx, double ny, Line& out) {
    const double norm = std::abs(nx) + std::abs(ny);
    if (!(norm > 1e-12)) return false;
    nx /= norm;
    ny /= norm;
    const double t = offset_of_area(block[4], std::abs(nx), std::abs(ny)) - 0.5;
    double err = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const double v = pixel_area(t - (nx * dx + ny * dy), nx, ny) - block[(dy + 1) * 3 + dx + 1];
            err += v * v;
        }
    out = Line{nx, ny, t, std::sqrt(err / 9.0)};
    return true;
}

}  // namespace

Line fit_line(const double block[9]) {
    const auto at = [&](int dx, int dy) { return block[(dy + 1) * 3 + dx + 1]; };
    // Youngs: the coverage grows into the covered side, so the outward normal is -grad.
    double gx = 0, gy = 0;
    for (int k = -1; k <= 1; ++k) {
        const double w = k == 0 ? 2.0 : 1.0;
        gx += w * (at(1, k) - at(-1, k));
        gy += w * (at(k, 1) - at(k, -1));
    }
    Line best;
    best.rms = std::numeric_limits<double>::infinity();
    const auto consider = [&](double nx, double ny) {
        if (nx * -gx + ny * -gy < 0) {  // orient outward, as Youngs' normal
            nx = -nx;
            ny = -ny;
        }
        Line l;
        if (try_normal(block, nx, ny, l) && l.rms < best.rms) best = l;
    };
    consider(-gx, -gy);
    // ELVIRA: across a near-horizontal line the column sums of the block change by its
    // slope per column, with the sign of the side covered (the covered side below, y
    // down: slope -d, normal (d, 1)); rows likewise for a near-vertical line. Backward,
    // forward and central differences.
    double cols[3], rows[3];
    for (int k = -1; k <= 1; ++k) {
        cols[k + 1] = at(k, -1) + at(k, 0) + at(k, 1);
        rows[k + 1] = at(-1, k) + at(0, k) + at(1, k);
    }
    const double sy = gy < 0 ? -1.0 : 1.0, sx = gx < 0 ? -1.0 : 1.0;
    for (const double d : {cols[1] - cols[0], cols[2] - cols[1], 0.5 * (cols[2] - cols[0])}) consider(sy * d, 1.0);
    for (const double d : {rows[1] - rows[0], rows[2] - rows[1], 0.5 * (rows[2] - rows[0])}) consider(1.0, sx * d);
    return best;
}

bool chord(const Line& line, double cx, double cy, double& x0, double& y0, double& x1, double& y1) {
    // Points n . (p - c) = t: p = c + t n / |n|^2 + s (-ny, nx).
    const double n2 = line.nx * line.nx + line.ny * line.ny;
    const double px = cx + line.t * line.nx / n2, py = cy + line.t * line.ny / n2;
    const double tx = -line.ny, ty = line.nx;
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    const auto clip = [&](double p, double d, double c) {
        if (std::abs(d) < 1e-15) {
            if (p < c - 0.5 || p > c + 0.5) lo = hi + 1;  // parallel and outside
            return;
        }
        const double a = (c - 0.5 - p) / d, b = (c + 0.5 - p) / d;
        lo = std::max(lo, std::min(a, b));
        hi = std::min(hi, std::max(a, b));
    };
    clip(px, tx, cx);
    clip(py, ty, cy);
    if (!(hi > lo)) return false;
    x0 = px + lo * tx;
    y0 = py + lo * ty;
    x1 = px + hi * tx;
    y1 = py + hi * ty;
    return true;
}

}  // namespace bixels::plic
