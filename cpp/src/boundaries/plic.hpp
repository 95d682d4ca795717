// Piecewise-linear interface reconstruction (PLIC) from area-sampled coverage, for
// detect_boundaries: a pixel's value is the area average of the scene over its square, so
// between two colours it is the covered fraction, and a straight boundary through the pixel
// is fixed by its normal and that fraction. The normal is the best of Youngs' gradient and
// ELVIRA's six slopes (from column and row sums of the 3 x 3 block, exact for lines) at
// fitting the exact areas of the 3 x 3 block; the offset makes the centre pixel's area
// exact.
#pragma once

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

struct Line {
    double nx = 0, ny = 0;  // outward normal of the covered side, |nx| + |ny| = 1
    double t = 0;           // the covered side is n . (p - centre) <= t
    double rms = 0;         // root mean square misfit over the 3 x 3 block
};

// The line of the centre pixel of a 3 x 3 block of coverages (row-major, block[4] the
// centre, each clamped to [0, 1]).
Line fit_line(const double block[9]);

// Where the line leaves the pixel square centred at (cx, cy): false when it misses it.
bool chord(const Line& line, double cx, double cy, double& x0, double& y0, double& x1, double& y1);

}  // namespace bixels::plic
