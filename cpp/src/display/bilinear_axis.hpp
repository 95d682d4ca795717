// The boundary-free bilinear part of a display along one axis (spec section 6). The
// bilinear interpolant L of the samples is separable, so the display of L at output pixel
// (u, v) is sum_j wy[v][j] sum_i wx[u][i] S(i, j), with one weight table per axis:
// - model Area: w[u][i] is the filter's exact integral of sample i's hat function (clamped
//   to the edge outside [0, size - 1]) over pixel u's footprint. On each piece between
//   the footprint's ends, the tent's peak and the sample positions, the filter and the hat
//   are both linear, so Simpson's rule on the piece is exact.
// - model Paper: L at the pixel centre, i.e. the hat functions there (two weights).
// Shared by render and the display operator, so that make inverts render exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bixels/display_model.hpp"
#include "bixels/evaluate.hpp"

namespace bixels {

class BilinearAxis {
public:
    // Output indices [u0, u1) of an axis of `size` samples shown at `scale`.
    BilinearAxis(int size, double scale, RenderFilter filter, DisplayModel model, std::int64_t u0,
                 std::int64_t u1)
        : u0_(u0), first_(std::size_t(u1 - u0)), count_(std::size_t(u1 - u0)) {
        const double radius = filter == RenderFilter::Tent ? 1.0 / scale : 0.5 / scale;
        stride_ = model == DisplayModel::Paper ? 2 : int(std::ceil(2.0 * radius)) + 2;
        stride_ = std::min(stride_, size);
        weights_.assign(first_.size() * std::size_t(stride_), 0.0);
        std::vector<double> w(std::size_t(size), 0.0), knots;
        for (std::int64_t u = u0; u < u1; ++u) {
            const double c = (double(u) + 0.5) / scale - 0.5;
            int lo = size, hi = -1;  // the samples given weight
            auto add = [&](double x, double weight) {  // weight times the hats at x
                if (weight == 0.0) return;
                int cell;
                double frac;
                locate_axis(x, size, cell, frac);
                w[std::size_t(cell)] += weight * (1.0 - frac);
                lo = std::min(lo, cell);
                hi = std::max(hi, cell);
                if (frac != 0.0) {
                    w[std::size_t(cell) + 1] += weight * frac;
                    hi = std::max(hi, cell + 1);
                }
            };
            if (model == DisplayModel::Paper) {
                add(c, 1.0);
            } else {
                // Breakpoints: the footprint's ends, the tent's peak, the samples inside.
                knots.clear();
                knots.push_back(c - radius);
                if (filter == RenderFilter::Tent) knots.push_back(c);
                for (double k = std::max(0.0, std::floor(c - radius) + 1.0); k < c + radius && k <= size - 1; ++k)
                    knots.push_back(k);
                knots.push_back(c + radius);
                std::sort(knots.begin(), knots.end());
                const int n = int(knots.size());
                auto filter_at = [&](double x) {
                    const double a = std::abs(x - c) / radius;
                    return filter == RenderFilter::Tent ? std::max(0.0, 1.0 - a) / radius : 0.5 / radius;
                };
                for (int i = 0; i + 1 < n; ++i) {
                    const double a = knots[i], b = knots[i + 1];
                    if (!(b > a)) continue;
                    const double m = 0.5 * (a + b), h = (b - a) / 6.0;
                    add(a, h * filter_at(a));
                    add(m, 4.0 * h * filter_at(m));
                    add(b, h * filter_at(b));
                }
            }
            const std::size_t e = std::size_t(u - u0);
            first_[e] = lo;
            count_[e] = hi - lo + 1;
            for (int i = lo; i <= hi; ++i) {
                weights_[e * std::size_t(stride_) + std::size_t(i - lo)] = w[std::size_t(i)];
                w[std::size_t(i)] = 0.0;
            }
        }
    }

    // Output index u reads samples [first(u), first(u) + count(u)) with weights(u).
    int first(std::int64_t u) const { return first_[std::size_t(u - u0_)]; }
    int count(std::int64_t u) const { return count_[std::size_t(u - u0_)]; }
    const double* weights(std::int64_t u) const {
        return weights_.data() + std::size_t(u - u0_) * std::size_t(stride_);
    }
    // The most samples any output index reads.
    int max_count() const { return stride_; }

private:
    std::int64_t u0_;
    std::vector<int> first_, count_;
    int stride_ = 2;
    std::vector<double> weights_;
};

}  // namespace bixels
