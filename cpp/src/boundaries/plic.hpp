// Piecewise-linear interface reconstruction (PLIC) from area-sampled coverage, for
// detect_boundaries: a pixel's value is the area average of the scene over its square, so
// between two colours it is the covered fraction, and a straight boundary through the pixel
// is fixed by its normal and that fraction. The normal is the best of Youngs' gradient and
// ELVIRA's six slopes (from column and row sums of the 3 x 3 block, exact for lines) at
// fitting the exact areas of the 3 x 3 block; the offset makes the centre pixel's area
// exact (in noise, both are fitted to the whole block). Beside a corner, in clean pixels,
// a one-sided slope fitting the two columns (or rows) away from it is taken instead. A
// stroke with both sides in the block is a band between two parallel lines (in a small
// letter's bowl or arch, bent alike), fitted likewise.
#pragma once

#include <cmath>

namespace bixels::plic {

// Area of {u : n . u <= alpha} in the unit square [0, 1]^2 for n >= 0 with n.x + n.y = 1.
double area_below(double alpha, double nx, double ny);
// The alpha whose area_below is `area` (in [0, 1]).
double offset_of_area(double area, double nx, double ny);

// Area of {p : n . (p - c) <= t} in the unit pixel square centred on c, any n with
// |n.x| + |n.y| = 1.
inline double pixel_area(double t, double nx, double ny) {
    return area_below(t + 0.5, nx < 0 ? -nx : nx, ny < 0 ? -ny : ny);
}

// Coverage noise (standard deviation) below which one pixel's area fixes a line's offset
// better than a fit over the block, and a band's three parameters fit its nine pixels
// reliably (clean and 8-bit pixels fall below it; noise and JPEG mostly above).
inline constexpr double kLowNoise = 0.01;

struct Line {
    double nx = 0, ny = 0;  // outward normal of the covered side, |nx| + |ny| = 1
    double t = 0;           // the covered side is n . (p - centre) <= t
    double rms = 0;         // root mean square misfit over the 3 x 3 block (a one-sided line's: over its six pixels)
};

// The line of the centre pixel of a 3 x 3 block of coverages (row-major, block[4] the
// centre, each clamped to [0, 1]). With raw, the same coverages unclamped, and their noise
// above kLowNoise, the line is fitted to the whole block (weighted least squares).
Line fit_line(const double block[9], const double* raw = nullptr, double noise = 0.0);

// The line fitted to the whole block's raw coverages (weighted least squares, the centre
// pixel the most), from `start`, for a boundary of the given curvature: along the line's
// unit normal e it lies at D + curvature / 2 s^2, s along the line from the centre pixel,
// so a positive curvature bends it away from the covered side. The line returned is the
// centre pixel's: of the bent boundary's area there.
Line fit_line_in_noise(const Line& start, const double raw[9], double noise, double curvature);

// A band between two parallel lines, for strokes thinner than the 3 x 3 block: covered
// where t0 < n . (p - centre) <= t1. Its sides are the lines {n, t1} and {-n, -t0}. Bent,
// both sides are moved along the normal by curvature / 2 s^2 |n| at s along the band (as
// fit_line_in_noise's boundary).
struct Band {
    double nx = 0, ny = 0;  // |nx| + |ny| = 1
    double t0 = 0, t1 = 0;
    double curvature = 0;   // both sides bent alike, as fit_line_in_noise's boundary
    double rms = 0;         // root mean square misfit over the 3 x 3 block
    // Side k's line through the centre pixel: the bent side's tangent there, moved to its
    // mean height over the pixel.
    Line side(int k) const {
        const double lift = curvature / 24.0 * std::hypot(nx, ny);
        return k ? Line{-nx, -ny, -(t0 + lift), rms} : Line{nx, ny, t1 + lift, rms};
    }
    double width() const { return (t1 - t0) / std::hypot(nx, ny); }  // in pixels
};

// The band best fitting a 3 x 3 block of coverages (as fit_line's): a stroke's cross
// section, its sides in the block, or both inside one pixel.
Band fit_band(const double block[9]);

// Where the line leaves the pixel square centred at (cx, cy): false when it misses it.
bool chord(const Line& line, double cx, double cy, double& x0, double& y0, double& x1, double& y1);

}  // namespace bixels::plic
