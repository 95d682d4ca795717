#include "boundaries/plic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bixels::plic {

// How far a straight line strays, per pixel, from a curved or cornered boundary over the
// block's outer pixels (coverage).
constexpr double kModelError = 0.05;
// A corner beside the centre pixel (see fit_line): a line of a one-sided difference fits
// its own six pixels within kOneSidedFit (RMS coverage: clean 8-bit edges of good contrast
// fit within a few thousandths), kOneSidedGain times better than the best line fits the
// block, and misses one of the three pixels it left out by kCornerOff or more (another arm
// cuts it off) and mixes the colours by more than kPureShare (where the left-out pixels
// are pure the other arm lies on a pixel side, and the steps between pure pixels place
// it); unless a parabola of curvature up to kMaxBend fits the block within kBendFit (the
// side of a disc of radius 2.5 or more, which one-sided lines cut short).
constexpr double kOneSidedFit = 0.005, kOneSidedGain = 4.0, kCornerOff = 0.5, kPureShare = 0.02;
constexpr double kMaxBend = 0.4, kBendFit = 0.02;
// A band is bent (curvature up to kMaxBandBend either way, in kBendSteps steps) where
// straight it misfits by more than kBandFit (RMS coverage), and taken bent where it fits
// within kBentFit and kBandBendGain times better; bent bands looser than that fit the
// corners of wide shapes and the tips of wedges. Its two ends hold kEndsAlike of each
// other's coverage or more (the pixels more than kEndAlong along it from the centre).
constexpr double kBandFit = 0.03, kBentFit = 0.06, kMaxBandBend = 1.0, kBandBendGain = 2.0;
constexpr double kEndsAlike = 0.5, kEndAlong = 0.3;
constexpr int kBendSteps = 4;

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

// d area_below / d alpha: the length of the line inside the square, over |n|.
double area_slope(double alpha, double nx, double ny) {
    const double m1 = std::min(nx, ny), m2 = std::max(nx, ny);
    if (!(alpha > 0.0 && alpha < 1.0)) return 0.0;
    if (m1 <= 0.0) return 1.0;
    if (alpha < m1) return alpha / (m1 * m2);
    if (alpha <= m2) return 1.0 / m2;
    return (1.0 - alpha) / (m1 * m2);
}

// The line with normal (nx, ny) through the centre pixel with its exact area, and its
// misfit over the block; false for a degenerate normal.
// stencil: the pixels the misfit is taken over (a bit each, row-major; all nine by default).
bool try_normal(const double block[9], double nx, double ny, Line& out, int stencil = 0777) {
    const double norm = std::abs(nx) + std::abs(ny);
    if (!(norm > 1e-12)) return false;
    nx /= norm;
    ny /= norm;
    const double t = offset_of_area(block[4], std::abs(nx), std::abs(ny)) - 0.5;
    double err = 0.0;
    int count = 0;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int k = (dy + 1) * 3 + dx + 1;
            if (!(stencil >> k & 1)) continue;
            const double v = pixel_area(t - (nx * dx + ny * dy), nx, ny) - block[k];
            err += v * v;
            ++count;
        }
    out = Line{nx, ny, t, std::sqrt(err / count)};
    return true;
}

// Levenberg-Marquardt on two parameters p over the block's nine residuals, weighted:
// residual(k, p0, p1, jacobian) gives pixel k's residual and, when jacobian is not null,
// its two derivatives. Stops after `iterations` or where no step lowers the weighted sum
// of squares, which it returns.
template <class Residual>
double fit_two(double p[2], const double weight[9], int iterations, Residual residual) {
    const auto error = [&](double p0, double p1) {
        double e = 0.0;
        for (int k = 0; k < 9; ++k) {
            const double r = residual(k, p0, p1, nullptr);
            e += weight[k] * r * r;
        }
        return e;
    };
    double err = error(p[0], p[1]);
    for (int iteration = 0; iteration < iterations; ++iteration) {
        double aa = 0, ab = 0, bb = 0, ar = 0, br = 0;
        for (int k = 0; k < 9; ++k) {
            double j[2];
            const double r = residual(k, p[0], p[1], j);
            aa += weight[k] * j[0] * j[0], ab += weight[k] * j[0] * j[1], bb += weight[k] * j[1] * j[1];
            ar += weight[k] * j[0] * r, br += weight[k] * j[1] * r;
        }
        const double lambda = 1e-3 * (aa + bb) + 1e-12;
        aa += lambda, bb += lambda;
        const double det = aa * bb - ab * ab;
        if (!(det > 0)) break;
        double sa = -(bb * ar - ab * br) / det, sb = -(aa * br - ab * ar) / det;
        bool improved = false;
        for (int k = 0; k < 6 && !improved; ++k, sa *= 0.5, sb *= 0.5) {
            const double e = error(p[0] + sa, p[1] + sb);
            if (e < err) p[0] += sa, p[1] += sb, err = e, improved = true;
        }
        if (!improved) break;
    }
    return err;
}

// The line of normal angle `angle` and offset t (as Line's, along the normal scaled to
// |nx| + |ny| = 1), bent by `curvature`: its area in the pixel (dx, dy) of the block. A
// curved boundary is taken as a line over each pixel, moved by its parabola's height at the
// pixel's place along the line (unit normal e, tangent (-ey, ex)).
double line_area(double angle, double t, double curvature, int dx, int dy) {
    const double ex = std::cos(angle), ey = std::sin(angle), norm = std::abs(ex) + std::abs(ey);
    const double nx = ex / norm, ny = ey / norm, s = -ey * dx + ex * dy;
    return pixel_area(t + 0.5 * curvature * s * s / norm - (nx * dx + ny * dy), nx, ny);
}

// The (angle, offset) p of a line bent by `curvature` whose areas best fit the block's
// coverages, weighted, from p as given: fit_two over line_area; the weighted sum of squares.
double fit_line_areas(double p[2], const double weight[9], const double coverage[9], double curvature, int iterations) {
    return fit_two(p, weight, iterations, [&](int k, double angle, double t, double* jacobian) {
        const int dx = k % 3 - 1, dy = k / 3 - 1;
        if (jacobian) {  // numerically: the angle moves the normal's L1 scaling too
            const double h = 1e-5;
            jacobian[0] = (line_area(angle + h, t, curvature, dx, dy) - line_area(angle - h, t, curvature, dx, dy)) / (2 * h);
            jacobian[1] = (line_area(angle, t + h, curvature, dx, dy) - line_area(angle, t - h, curvature, dx, dy)) / (2 * h);
        }
        return line_area(angle, t, curvature, dx, dy) - coverage[k];
    });
}

// Whether a curved boundary (a parabola, of curvature up to kMaxBend either way) explains
// the block where no line does: a small disc's side, not a corner. From the best line.
bool bends_through(const double block[9], const Line& start) {
    const double unit[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    for (double curvature = -kMaxBend; curvature <= kMaxBend + 1e-9; curvature += kMaxBend / 4) {
        if (curvature == 0) continue;
        double p[2] = {std::atan2(start.ny, start.nx), start.t};
        if (std::sqrt(fit_line_areas(p, unit, block, curvature, 6) / 9.0) <= kBendFit) return true;
    }
    return false;
}

// Beside a corner no line fits the whole block, and the best (`best`) misfits alike on
// both sides of the corner, tilted towards it; a one-sided difference is exact for the
// line over its own two columns (or rows), the side away from the corner (as ENO schemes
// choose their stencils). True, with that line in `out` (its misfit over its six pixels),
// where it is taken (see kOneSidedFit). g: Youngs' gradient; cols, rows: the block's sums.
bool one_sided_line(const double block[9], double gx, double gy, const double cols[3], const double rows[3],
                    const Line& best, Line& out) {
    out.rms = std::numeric_limits<double>::infinity();
    int stencil_taken = 0;
    const auto consider = [&](double nx, double ny, int stencil) {
        if (nx * -gx + ny * -gy < 0) nx = -nx, ny = -ny;
        Line l;
        if (try_normal(block, nx, ny, l, stencil) && l.rms < out.rms) out = l, stencil_taken = stencil;
    };
    const double sy = gy < 0 ? -1.0 : 1.0, sx = gx < 0 ? -1.0 : 1.0;
    consider(sy * (cols[1] - cols[0]), 1.0, 0333);  // columns 0 and 1
    consider(sy * (cols[2] - cols[1]), 1.0, 0666);  // columns 1 and 2
    consider(1.0, sx * (rows[1] - rows[0]), 0077);  // rows 0 and 1
    consider(1.0, sx * (rows[2] - rows[1]), 0770);  // rows 1 and 2
    if (!(out.rms <= kOneSidedFit && out.rms * kOneSidedGain < best.rms)) return false;
    double off = 0;      // the line's largest misfit over the pixels it left out
    bool mixed = false;  // and whether one of them mixes the colours
    for (int k = 0; k < 9; ++k)
        if (!(stencil_taken >> k & 1)) {
            const int dx = k % 3 - 1, dy = k / 3 - 1;
            off = std::max(off, std::abs(pixel_area(out.t - (out.nx * dx + out.ny * dy), out.nx, out.ny) - block[k]));
            mixed = mixed || (block[k] > kPureShare && block[k] < 1 - kPureShare);
        }
    return off >= kCornerOff && mixed && !bends_through(block, best);
}

}  // namespace

Line fit_line(const double block[9], const double* raw, double noise) {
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
    // Beside a corner, in clean pixels (in noise six pixels fit anything as well), the line
    // of the side away from it.
    Line one_sided;
    if (std::isfinite(best.rms) && !(raw && noise > kLowNoise) &&
        one_sided_line(block, gx, gy, cols, rows, best, one_sided))
        return one_sided;
    // In noise one pixel fixes the offset poorly: the whole block's raw coverages fit it.
    if (!std::isfinite(best.rms) || !raw || !(noise > kLowNoise)) return best;
    return fit_line_in_noise(best, raw, noise, 0.0);
}

Line fit_line_in_noise(const Line& start, const double raw[9], double noise, double curvature) {
    // The centre pixel weighed by the noise alone, the others by the noise and how far the
    // model strays from a cornered boundary (or a curved one, unbent) over them.
    double weight[9];
    for (int k = 0; k < 9; ++k) weight[k] = 1.0 / (noise * noise + (k == 4 ? 0.0 : kModelError * kModelError));
    double p[2] = {std::atan2(start.ny, start.nx), start.t};  // angle, offset
    fit_line_areas(p, weight, raw, curvature, 8);
    const double ex = std::cos(p[0]), ey = std::sin(p[0]), norm = std::abs(ex) + std::abs(ey);
    return Line{ex / norm, ey / norm, p[1], start.rms};  // PLIC's misfit: does one line explain the block
}

namespace {

// The best band of normal (cos a, sin a), L1-normalised, both sides bent by `curvature` as
// line_area's boundary: the offsets of its sides fitted (`iterations` steps) from the
// centre of the block's coverage along the normal and a width that makes its total.
Band fit_band_at(const double block[9], double angle, double curvature = 0.0, int iterations = 4) {
    Band b;
    const double c = std::cos(angle), s = std::sin(angle), norm = std::abs(c) + std::abs(s);
    b.nx = c / norm;
    b.ny = s / norm;
    b.curvature = curvature;
    // Each pixel's centre along the normal, less the bend's height at its place along the band.
    double shift[9], mass = 0, moment = 0;
    for (int k = 0; k < 9; ++k) {
        const int dx = k % 3 - 1, dy = k / 3 - 1;
        const double along = -s * dx + c * dy;
        shift[k] = b.nx * dx + b.ny * dy - 0.5 * curvature * along * along / norm;
        mass += block[k];
        moment += block[k] * shift[k];
    }
    if (!(mass > 1e-9)) return b.rms = 1.0, b;
    // The band's middle crosses the block over about 3 / max(|cos|, |sin|) pixels, so the
    // block's total is about that times its width.
    const double ax = std::abs(b.nx), ay = std::abs(b.ny);
    const double centre = moment / mass, width = mass * std::max(ax, ay) / 3.0;
    // The sides' offsets, with the areas' exact derivatives; either may be the lower.
    double p[2] = {centre - 0.5 * width, centre + 0.5 * width};
    const double unit[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    // From the moments' start, a few steps do (the hot loop of a stroke's pixels).
    const double err = fit_two(p, unit, iterations, [&](int k, double t0, double t1, double* jacobian) {
        const double u0 = t0 - shift[k] + 0.5, u1 = t1 - shift[k] + 0.5;
        const double sign = t1 >= t0 ? 1.0 : -1.0;
        if (jacobian) jacobian[0] = -sign * area_slope(u0, ax, ay), jacobian[1] = sign * area_slope(u1, ax, ay);
        return sign * (area_below(u1, ax, ay) - area_below(u0, ax, ay)) - block[k];
    });
    b.t0 = std::min(p[0], p[1]);
    b.t1 = std::max(p[0], p[1]);
    b.rms = std::sqrt(err / 9.0);
    return b;
}

// Whether the band's two ends (the pixels either side of the centre along it) hold alike
// much of it: a bent band's sides stay apart as a stroke's do, where a thin wedge's close
// in (a bent band fits a needle's tip too).
bool carried_alike(const double block[9], const Band& band) {
    double end[2] = {0, 0};
    for (int k = 0; k < 9; ++k) {
        const double along = -band.ny * (k % 3 - 1) + band.nx * (k / 3 - 1);
        if (std::abs(along) > kEndAlong) end[along > 0] += block[k];
    }
    return std::min(end[0], end[1]) >= kEndsAlike * std::max(end[0], end[1]);
}

}  // namespace

Band fit_band(const double block[9]) {
    // Bands are symmetric: normals over half a turn. The coverage's second moments point
    // along a stroke; that normal and four more, 45 degrees apart, then a golden-section
    // search around the best.
    constexpr double kPi = 3.14159265358979323846;
    double mass = 0, mx = 0, my = 0;
    for (int k = 0; k < 9; ++k) mass += block[k], mx += block[k] * (k % 3 - 1), my += block[k] * (k / 3 - 1);
    double sxx = 0, syy = 0, sxy = 0;
    if (mass > 1e-9) {
        mx /= mass, my /= mass;
        for (int k = 0; k < 9; ++k) {
            const double dx = k % 3 - 1 - mx, dy = k / 3 - 1 - my;
            sxx += block[k] * dx * dx, syy += block[k] * dy * dy, sxy += block[k] * dx * dy;
        }
    }
    const double along = 0.5 * std::atan2(2 * sxy, sxx - syy);
    Band best;
    best.rms = std::numeric_limits<double>::infinity();
    double best_angle = 0;
    for (const double a : {along + 0.5 * kPi, 0.0, 0.25 * kPi, 0.5 * kPi, 0.75 * kPi}) {
        const Band b = fit_band_at(block, a);
        if (b.rms < best.rms) best = b, best_angle = a;
    }
    double lo = best_angle - kPi / 8, hi = best_angle + kPi / 8;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    Band b1 = fit_band_at(block, x1), b2 = fit_band_at(block, x2);
    for (int k = 0; k < 8; ++k) {
        if (b1.rms < b2.rms) {
            hi = x2, x2 = x1, b2 = b1;
            x1 = hi - g * (hi - lo);
            b1 = fit_band_at(block, x1);
        } else {
            lo = x1, x1 = x2, b1 = b2;
            x2 = lo + g * (hi - lo);
            b2 = fit_band_at(block, x2);
        }
    }
    for (const Band& b : {b1, b2})
        if (b.rms < best.rms) best = b;
    // A small letter's bowl or arch: no straight band fits, a bent one may. Each bend over
    // normals within 22.5 degrees of the straight band's, each fitted by one step from the
    // moments' start; the best of them fitted in full.
    if (best.rms > kBandFit) {
        const Band straight = best;
        const double angle = std::atan2(best.ny, best.nx);
        Band bent;
        bent.rms = std::numeric_limits<double>::infinity();
        double bent_angle = angle;
        for (int step = -kBendSteps; step <= kBendSteps; ++step) {
            if (step == 0) continue;
            for (int turn = -4; turn <= 4; ++turn) {
                const double a = angle + turn * kPi / 32;
                const Band b = fit_band_at(block, a, kMaxBandBend * step / kBendSteps, 1);
                if (b.rms < bent.rms && carried_alike(block, b)) bent = b, bent_angle = a;
            }
        }
        if (std::isfinite(bent.rms)) bent = fit_band_at(block, bent_angle, bent.curvature);
        if (carried_alike(block, bent) && bent.rms * kBandBendGain <= straight.rms && bent.rms <= kBentFit)
            best = bent;
    }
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
