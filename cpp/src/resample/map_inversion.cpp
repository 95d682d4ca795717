#include "resample/map_inversion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bixels/error.hpp"

namespace bixels::resample {

namespace {

constexpr int kMaxIterations = 40;
// Finite-difference step, in destination samples: the residual is measured exactly, so
// the Jacobian's own error only slows convergence a little.
constexpr double kStep = 1e-4;
// Newton steps longer than this (destination samples) are shortened: the seed is within
// about a destination sample of the answer, so a longer step is overshooting.
constexpr double kMaxMove = 4.0;
// Converged when the residual is below kTolerance times max(1, |p|); kept if below
// kAccept after the last iteration.
constexpr double kTolerance = 1e-10;
constexpr double kAccept = 1e-6;

}  // namespace

NumericInverse::NumericInverse(const CoordinateMap& inverse, const std::vector<double>& sources, int width,
                               int height)
    : inverse_(inverse), sources_(sources), width_(width) {
    const std::size_t n = std::size_t(width) * std::size_t(height);
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    std::size_t finite = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double x = sources[2 * k], y = sources[2 * k + 1];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        ++finite;
        x0_ = std::min(x0_, x);
        y0_ = std::min(y0_, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
    }
    if (!finite) throw Error("warp: the inverse map gives no finite source position for any destination sample");
    if (!std::isfinite(x1 - x0_) || !std::isfinite(y1 - y0_))
        throw Error("warp: the inverse map's source positions spread too far to invert it");
    x1_ = x1;
    y1_ = y1;
    // About four seeds per cell.
    const double extent = std::max(x1 - x0_, y1 - y0_);
    cell_ = std::max({std::sqrt(std::max((x1 - x0_) * (y1 - y0_), 0.0) * 4.0 / double(finite)),
                      extent / 4096.0, 1e-9});
    cells_x_ = int(std::min((x1 - x0_) / cell_, 4096.0)) + 1;
    cells_y_ = int(std::min((y1 - y0_) / cell_, 4096.0)) + 1;
    auto cell_of = [&](std::size_t k) {
        const int cx = std::min(int((sources[2 * k] - x0_) / cell_), cells_x_ - 1);
        const int cy = std::min(int((sources[2 * k + 1] - y0_) / cell_), cells_y_ - 1);
        return std::size_t(cy) * cells_x_ + cx;
    };
    const std::size_t cells = std::size_t(cells_x_) * cells_y_;
    start_.assign(cells + 1, 0);
    for (std::size_t k = 0; k < n; ++k)
        if (std::isfinite(sources[2 * k]) && std::isfinite(sources[2 * k + 1])) ++start_[cell_of(k) + 1];
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    items_.resize(start_[cells]);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
        if (std::isfinite(sources[2 * k]) && std::isfinite(sources[2 * k + 1])) items_[fill[cell_of(k)]++] = k;
}

std::size_t NumericInverse::nearest_seed(double px, double py) const {
    // A point outside the seeds' box starts from the seed nearest its projection onto the
    // box: Newton walks on from there, and the search stays short.
    px = std::clamp(px, x0_, x1_);
    py = std::clamp(py, y0_, y1_);
    const int cx = std::min(int((px - x0_) / cell_), cells_x_ - 1);
    const int cy = std::min(int((py - y0_) / cell_), cells_y_ - 1);
    double best2 = std::numeric_limits<double>::infinity();
    std::size_t best = 0;
    for (int r = 0; r <= std::max(cells_x_, cells_y_); ++r) {
        for (int y = std::max(cy - r, 0); y <= std::min(cy + r, cells_y_ - 1); ++y)
            for (int x = std::max(cx - r, 0); x <= std::min(cx + r, cells_x_ - 1); ++x) {
                if (std::max(std::abs(x - cx), std::abs(y - cy)) != r) continue;
                const std::size_t c = std::size_t(y) * cells_x_ + x;
                for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
                    const std::size_t s = items_[k];
                    const double ex = sources_[2 * s] - px, ey = sources_[2 * s + 1] - py;
                    if (ex * ex + ey * ey < best2) {
                        best2 = ex * ex + ey * ey;
                        best = s;
                    }
                }
            }
        // Seeds not yet seen lie at least r cells away.
        if (best2 <= (r * cell_) * (r * cell_)) break;
    }
    return best;
}

void NumericInverse::apply(double* xy, std::size_t n) const {
    std::vector<double> target(xy, xy + 2 * n), residual(n, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(target[2 * i]) || !std::isfinite(target[2 * i + 1])) {
            xy[2 * i] = xy[2 * i + 1] = NAN;
            continue;
        }
        const std::size_t s = nearest_seed(target[2 * i], target[2 * i + 1]);
        xy[2 * i] = double(s % std::size_t(width_));
        xy[2 * i + 1] = double(s / std::size_t(width_));
        active.push_back(i);
    }
    std::vector<double> batch;
    for (int iteration = 0; iteration < kMaxIterations && !active.empty(); ++iteration) {
        // The point and its two finite-difference neighbours, all in one call.
        batch.resize(6 * active.size());
        for (std::size_t a = 0; a < active.size(); ++a) {
            const double qx = xy[2 * active[a]], qy = xy[2 * active[a] + 1];
            double* b = batch.data() + 6 * a;
            b[0] = qx, b[1] = qy, b[2] = qx + kStep, b[3] = qy, b[4] = qx, b[5] = qy + kStep;
        }
        inverse_.apply(batch.data(), 3 * active.size());
        std::size_t keep = 0;
        for (std::size_t a = 0; a < active.size(); ++a) {
            const std::size_t i = active[a];
            const double* b = batch.data() + 6 * a;
            const double rx = b[0] - target[2 * i], ry = b[1] - target[2 * i + 1];
            residual[i] = std::sqrt(rx * rx + ry * ry);
            const double scale = std::max({1.0, std::abs(target[2 * i]), std::abs(target[2 * i + 1])});
            if (residual[i] <= kTolerance * scale) continue;  // converged
            const double j00 = (b[2] - b[0]) / kStep, j10 = (b[3] - b[1]) / kStep;
            const double j01 = (b[4] - b[0]) / kStep, j11 = (b[5] - b[1]) / kStep;
            const double det = j00 * j11 - j01 * j10;
            double mx = -(j11 * rx - j01 * ry) / det, my = -(-j10 * rx + j00 * ry) / det;
            if (!std::isfinite(mx) || !std::isfinite(my)) {
                residual[i] = std::numeric_limits<double>::infinity();  // singular or outside the map
                continue;
            }
            const double move = std::sqrt(mx * mx + my * my);
            if (move > kMaxMove) mx *= kMaxMove / move, my *= kMaxMove / move;
            xy[2 * i] += mx;
            xy[2 * i + 1] += my;
            active[keep++] = i;
        }
        active.resize(keep);
    }
    // Points still moving after the last iteration: measure where that last step took them.
    if (!active.empty()) {
        batch.resize(2 * active.size());
        for (std::size_t a = 0; a < active.size(); ++a)
            batch[2 * a] = xy[2 * active[a]], batch[2 * a + 1] = xy[2 * active[a] + 1];
        inverse_.apply(batch.data(), active.size());
        for (std::size_t a = 0; a < active.size(); ++a) {
            const std::size_t i = active[a];
            residual[i] = std::hypot(batch[2 * a] - target[2 * i], batch[2 * a + 1] - target[2 * i + 1]);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isnan(xy[2 * i])) continue;
        if (!(residual[i] <= kAccept)) {
            xy[2 * i] = xy[2 * i + 1] = NAN;
            continue;
        }
        max_residual_ = std::max(max_residual_, residual[i]);
    }
}

}  // namespace bixels::resample
