// Internal to resampling: a forward map recovered numerically from an inverse map, for
// warps given only as destination -> source (callables, displacement fields).
#pragma once

#include <cstddef>
#include <vector>

#include "bixels/coordinate_map.hpp"

namespace bixels::resample {

class NumericInverse final : public CoordinateMap {
public:
    // `sources` holds inverse(X) for every destination sample X of a width x height grid
    // (x, y pairs, row-major; NaN where the map has none): the seeds of the iteration.
    NumericInverse(const CoordinateMap& inverse, const std::vector<double>& sources, int width, int height);

    // Source points to destination points q with inverse(q) = p, by Newton's method with a
    // finite-difference Jacobian, all points at once (the inverse map is called from this
    // thread only, a few large batches per iteration). Points that do not converge come
    // back as NaN.
    void apply(double* xy, std::size_t n) const override;
    bool thread_safe() const override { return false; }

    // Largest |inverse(q) - p| over the points that converged, in source samples.
    double max_residual() const { return max_residual_; }

private:
    // The destination sample whose source position lies nearest p (a bucket grid over
    // the sources' bounding box, searched in rings).
    std::size_t nearest_seed(double px, double py) const;

    const CoordinateMap& inverse_;
    const std::vector<double>& sources_;
    int width_;
    double x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0, cell_ = 1;  // the seeds' box, cell size
    int cells_x_ = 1, cells_y_ = 1;
    std::vector<std::size_t> start_, items_;
    mutable double max_residual_ = 0;
};

}  // namespace bixels::resample
