// One axis of a render (spec sections 1 and 6): output pixel u at scale s has its centre at
// sample coordinate (u + 0.5) / s - 0.5; its q supersamples sit at the centres of q equal
// slices of it, so supersample j (counted over the whole axis) sits at
// ((j + 0.5) / q) / s - 0.5. The filter spreads each supersample's residue over the output
// pixels: the box over the pixel's own q, the tent of one output pixel radius over 2q
// (2q - 1 for odd q) reaching half a pixel into each neighbour. Weights sum to 1 per pixel.
// Shared by the renderer and the display operator so both sample the same points.
// AxisCells locates a range of such positions in the tile grid, once per render.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "bixels/evaluate.hpp"
#include "bixels/output_size.hpp"
#include "bixels/render.hpp"

namespace bixels {

constexpr int kMaxSupersample = 64;
static_assert(kMaxOutputSide <= std::numeric_limits<int>::max() / kMaxSupersample,
              "every supersample index of an output axis fits an int");

// Positions along one axis, located in the tile grid the way evaluate() does it.
struct AxisCells {
    std::int64_t first = 0;  // axis index of entry 0
    std::vector<int> cell;
    std::vector<double> frac;

    template <class Position>
    AxisCells(const Image& img, bool x_axis, std::int64_t begin, std::int64_t end, Position pos)
        : first(begin), cell(std::size_t(end - begin)), frac(std::size_t(end - begin)) {
        for (std::int64_t i = begin; i < end; ++i) {
            const double p = pos(i);
            const TilePoint t = x_axis ? locate(img, p, 0.0) : locate(img, 0.0, p);
            cell[std::size_t(i - begin)] = x_axis ? t.tx : t.ty;
            frac[std::size_t(i - begin)] = x_axis ? t.dx : t.dy;
        }
    }

    // Where each cell of [c0, c1) starts in the table: cell c holds entries
    // [starts[c - c0], starts[c - c0 + 1]). The cells must cover the table.
    std::vector<std::size_t> cell_starts(int c0, int c1) const {
        std::vector<std::size_t> starts(std::size_t(c1 - c0) + 1, cell.size());
        for (std::size_t i = cell.size(); i-- > 0;) starts[std::size_t(cell[i] - c0)] = i;
        for (std::size_t t = starts.size() - 1; t-- > 0;)  // cells no entry falls in
            starts[t] = std::min(starts[t], starts[t + 1]);
        return starts;
    }
};

class FilterAxis {
public:
    FilterAxis(double scale, int q, RenderFilter filter) : scale_(scale), q_(q) {
        margin_ = filter == RenderFilter::Tent ? q / 2 : 0;
        for (int ph = 0; ph < q; ++ph) {
            const double d = (ph + 0.5) / q - 0.5;  // offset from the pixel centre, in pixels
            const double a = d < 0 ? -d : d;
            own_[ph] = filter == RenderFilter::Tent ? (1.0 - a) / q : 1.0 / q;
            neighbour_[ph] = filter == RenderFilter::Tent ? a / q : 0.0;
            step_[ph] = d < 0 ? -1 : 1;
        }
        // The footprint's weights in order, and their running sums and first moments.
        const int n = q + 2 * margin_;
        for (int t = 0; t < n; ++t) {
            const double w = t < margin_ ? neighbour_[q - margin_ + t]
                             : t < margin_ + q ? own_[t - margin_] : neighbour_[t - margin_ - q];
            weight_[t] = w;
            sum_[t + 1] = sum_[t] + w;
            moment_[t + 1] = moment_[t] + w * t;
        }
        step_size_ = 1.0 / (double(q) * scale);
    }

    int supersample() const { return q_; }
    // How many supersamples of each neighbour pixel a pixel's footprint takes in.
    int margin() const { return margin_; }
    double pixel_centre(std::int64_t u) const { return (double(u) + 0.5) / scale_ - 0.5; }
    double supersample_position(std::int64_t j) const {
        return ((double(j) + 0.5) / q_) / scale_ - 0.5;
    }
    // The supersamples feeding output pixel u: [first_supersample(u), end_supersample(u)).
    std::int64_t first_supersample(std::int64_t u) const { return u * q_ - margin_; }
    std::int64_t end_supersample(std::int64_t u) const { return (u + 1) * q_ + margin_; }

    // Footprint entry t of pixel u is supersample first_supersample(u) + t, t < length.
    int footprint_length() const { return q_ + 2 * margin_; }
    // Sum of the footprint's weights w_t over entries [t0, t1), and of w_t * t.
    double weight_sum(int t0, int t1) const { return sum_[t1] - sum_[t0]; }
    double weight_moment(int t0, int t1) const { return moment_[t1] - moment_[t0]; }
    double footprint_weight(int t) const { return weight_[t]; }
    // Distance between consecutive supersamples, in samples.
    double supersample_step() const { return step_size_; }

    // The pixels of [u0, u1) whose footprint holds no position outside [0, size - 1]: for
    // them the supersamples' local coordinate is affine in the footprint entry.
    void unclamped_pixels(std::int64_t u0, std::int64_t u1, int size, std::int64_t& lin0,
                          std::int64_t& lin1) const {
        lin0 = u1;
        lin1 = u0;
        for (std::int64_t u = u0; u < u1; ++u)
            if (supersample_position(first_supersample(u)) >= 0.0 &&
                supersample_position(end_supersample(u) - 1) <= size - 1) {
                lin0 = std::min(lin0, u);
                lin1 = u + 1;
            }
    }

    // For each pixel u in [u_lo, u_hi) whose footprint meets supersamples [ja, jb), all in
    // the cell at `origin`: f(u, w0, w1) with w0 the sum of the weights inside and w1 the
    // sum of weight * local coordinate. A line a + b * local sampled there and filtered
    // gives a * w0 + b * w1. Pixels in [lin0, lin1) take both sums from the running sums;
    // others read the clamped local coordinates from `cells`.
    template <class F>
    void for_each_pixel(std::int64_t ja, std::int64_t jb, std::int64_t u_lo, std::int64_t u_hi,
                        std::int64_t lin0, std::int64_t lin1, int origin, const AxisCells& cells,
                        F&& f) const {
        const int len = footprint_length();
        const std::int64_t u0 = std::max(pixel_of(ja - margin_), u_lo);
        const std::int64_t u1 = std::min(-pixel_of(-(jb + margin_)), u_hi);  // ceil division
        for (std::int64_t u = u0; u < u1; ++u) {
            const std::int64_t base = first_supersample(u);
            const int t0 = int(std::max<std::int64_t>(0, ja - base));
            const int t1 = int(std::min<std::int64_t>(len, jb - base));
            if (t0 >= t1) continue;
            const double w0 = weight_sum(t0, t1);
            double w1 = 0.0;
            if (u >= lin0 && u < lin1) {
                const std::size_t e = std::size_t(base - cells.first);  // unclamped: cell + frac
                w1 = (cells.cell[e] - origin + cells.frac[e]) * w0 + step_size_ * weight_moment(t0, t1);
            } else {
                for (int t = t0; t < t1; ++t)
                    w1 += weight_[t] * cells.frac[std::size_t(base + t - cells.first)];
            }
            f(u, w0, w1);
        }
    }

    // The output pixel holding supersample j and j's place in it.
    std::int64_t pixel_of(std::int64_t j) const {
        return j >= 0 ? j / q_ : -((-j + q_ - 1) / q_);
    }
    int phase_of(std::int64_t j) const { return int(j - pixel_of(j) * q_); }

    // A supersample of phase ph feeds its own pixel with own_weight(ph) and the pixel
    // neighbour_step(ph) away with neighbour_weight(ph) (zero for the box).
    double own_weight(int ph) const { return own_[ph]; }
    double neighbour_weight(int ph) const { return neighbour_[ph]; }
    int neighbour_step(int ph) const { return step_[ph]; }

private:
    double scale_;
    int q_;
    int margin_ = 0;
    double own_[kMaxSupersample] = {};
    double neighbour_[kMaxSupersample] = {};
    int step_[kMaxSupersample] = {};
    double weight_[2 * kMaxSupersample] = {};
    double sum_[2 * kMaxSupersample + 1] = {};
    double moment_[2 * kMaxSupersample + 1] = {};
    double step_size_ = 1.0;
};

}  // namespace bixels
