// Assembling R, the residue part of render at scale 1, with the renderer's own sampling
// (FilterAxis, TileLayout): for each boundary tile and each output pixel its supersamples
// feed, the filter weights times (1, dx, dy, dx dy) are summed per region over the
// supersamples (four moments, whatever the channel count), then multiplied into the
// region's residue patch to give the weights of the samples it reads. Workers own bands of
// output rows, as in render, so no two write one row. Under the model Area the bilinear
// part F - I takes render's exact weights (BilinearAxis).
#include "bixels/display_operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bixels/error.hpp"
#include "bixels/parallel.hpp"
#include "display/bilinear_axis.hpp"
#include "display/filter_axis.hpp"
#include "display/residue.hpp"

namespace bixels {

namespace {

constexpr int kRadius = 2;  // at scale 1 a pixel's row reads samples within two of it
constexpr int kStencil = (2 * kRadius + 1) * (2 * kRadius + 1);
constexpr int kSlots = 4;   // output pixels a tile's supersamples feed, per axis

// The pixels [lo, hi) fed by the supersamples [ja, jb) of one axis, inside [0, size).
void fed_pixels(const FilterAxis& axis, std::int64_t ja, std::int64_t jb, int size,
                std::int64_t& lo, std::int64_t& hi) {
    lo = std::max<std::int64_t>(axis.pixel_of(ja - axis.margin()), 0);
    hi = std::min<std::int64_t>(-axis.pixel_of(-(jb + axis.margin())), size);
}

}  // namespace

DisplayOperator::DisplayOperator(const Image& img, RenderFilter filter, int supersample, int threads,
                                 DisplayModel model)
    : width_(img.width()), height_(img.height()) {
    if (supersample < 1 || supersample > kMaxSupersample)
        throw Error("display operator supersample must lie in 1-" + std::to_string(kMaxSupersample) +
                    ", got " + std::to_string(supersample));
    if (threads < 0) throw Error("threads must be 0 (all cores) or more");
    if (std::size_t(width_) * std::size_t(height_) > std::size_t(UINT32_MAX))
        throw Error("display operator: image of " + std::to_string(width_) + " x " +
                    std::to_string(height_) + " samples is too large");
    const int W = width_, H = height_;
    const bool area = model == DisplayModel::Area;
    const bool tiled = W >= 2 && H >= 2;  // no tiles, no boundaries
    const FilterAxis axis(1.0, supersample, filter);
    const AxisCells sx(img, true, axis.first_supersample(0), axis.end_supersample(W - 1),
                       [&](std::int64_t j) { return axis.supersample_position(j); });
    const AxisCells sy(img, false, axis.first_supersample(0), axis.end_supersample(H - 1),
                       [&](std::int64_t k) { return axis.supersample_position(k); });
    const std::vector<std::size_t> xs = tiled ? sx.cell_starts(0, W - 1) : std::vector<std::size_t>{};
    const std::vector<std::size_t> ys = tiled ? sy.cell_starts(0, H - 1) : std::vector<std::size_t>{};
    const BoundaryTiles tiles = tiled ? BoundaryTiles(img, 0, W - 1, 0, H - 1) : BoundaryTiles();
    if (tiles.empty() && !area) return;
    std::int64_t lin0, lin1;
    axis.unclamped_pixels(0, W, W, lin0, lin1);

    auto fed = [&](const AxisCells& cells, const std::vector<std::size_t>& starts, int t, int size,
                   std::int64_t& lo, std::int64_t& hi) {
        fed_pixels(axis, cells.first + std::int64_t(starts[t]), cells.first + std::int64_t(starts[t + 1]),
                   size, lo, hi);
        if (hi - lo > kSlots) throw std::logic_error("bixels: a tile feeds too many pixels");
    };

    // The rows: every pixel for the area model, else every pixel a boundary tile's
    // supersamples feed.
    std::vector<std::int32_t> index(std::size_t(W) * H, area ? 0 : -1);
    for (int ty = 0; ty < H - 1 && !area; ++ty) {
        if (!tiles.row_has_boundaries(ty)) continue;
        std::int64_t v0, v1;
        fed(sy, ys, ty, H, v0, v1);
        for (const int* t = tiles.row_begin(ty); t != tiles.row_end(ty); ++t) {
            std::int64_t u0, u1;
            fed(sx, xs, *t, W, u0, u1);
            for (std::int64_t v = v0; v < v1; ++v)
                for (std::int64_t u = u0; u < u1; ++u) index[std::size_t(v) * W + std::size_t(u)] = 0;
        }
    }
    for (std::size_t p = 0; p < index.size(); ++p)
        if (index[p] == 0) {
            index[p] = std::int32_t(pixels_.size());
            pixels_.push_back(std::uint32_t(p));
        }
    std::vector<double> stencils(pixels_.size() * kStencil, 0.0);
    if (area) {  // F - I, separable, with render's own weights
        const BilinearAxis kx(W, 1.0, filter, model, 0, W), ky(H, 1.0, filter, model, 0, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                double* st = stencils.data() + std::size_t(index[std::size_t(y) * W + x]) * kStencil;
                for (int j = 0; j < ky.count(y); ++j)
                    for (int i = 0; i < kx.count(x); ++i) {
                        const int ox = kx.first(x) + i - x, oy = ky.first(y) + j - y;
                        if (ox < -kRadius || ox > kRadius || oy < -kRadius || oy > kRadius)
                            throw std::logic_error("bixels: a bilinear average reaches too far");
                        st[(oy + kRadius) * (2 * kRadius + 1) + ox + kRadius] += ky.weights(y)[j] * kx.weights(x)[i];
                    }
                st[kRadius * (2 * kRadius + 1) + kRadius] -= 1.0;
            }
    }

    // Output rows [r0, r1), from the tile rows that feed them.
    auto assemble = [&](std::int64_t r0, std::int64_t r1) {
        const int ty0 = sy.cell[std::size_t(axis.first_supersample(r0) - sy.first)];
        const int ty1 = sy.cell[std::size_t(axis.end_supersample(r1 - 1) - 1 - sy.first)];
        PatchMatrix patch[kMaxResidueRegions];
        for (int ty = ty0; ty <= ty1; ++ty) {
            if (!tiles.row_has_boundaries(ty)) continue;
            std::int64_t v0, v1;
            fed(sy, ys, ty, H, v0, v1);
            for (const int* t = tiles.row_begin(ty); t != tiles.row_end(ty); ++t) {
                const int tx = *t;
                const TileLayout layout(tile_geometry(img, tx, ty));
                for (int r = 0; r < layout.region_count(); ++r)
                    residue_patch(img, tx, ty, layout.geometry(), layout.region(r), patch[r]);
                std::int64_t u0, u1;
                fed(sx, xs, tx, W, u0, u1);
                // moments[v][u][region] = sums of w * (1, dx, dy, dx dy).
                double moments[kSlots][kSlots][kMaxResidueRegions][4] = {};
                for (std::size_t k = ys[ty]; k < ys[ty + 1]; ++k) {
                    const std::int64_t kk = sy.first + std::int64_t(k);
                    const int ph = axis.phase_of(kk);
                    const std::int64_t own = axis.pixel_of(kk), nb = own + axis.neighbour_step(ph);
                    const double dy = sy.frac[k];
                    std::int64_t rows[2];
                    double wv[2];
                    int n = 0;
                    if (own >= r0 && own < r1) { rows[n] = own; wv[n++] = axis.own_weight(ph); }
                    if (axis.neighbour_weight(ph) > 0.0 && nb >= r0 && nb < r1) {
                        rows[n] = nb;
                        wv[n++] = axis.neighbour_weight(ph);
                    }
                    if (!n) continue;
                    layout.for_each_run(dy, sx.frac.data(), xs[tx], xs[tx + 1], [&](std::size_t a, std::size_t b, int region) {
                        axis.for_each_pixel(sx.first + std::int64_t(a), sx.first + std::int64_t(b), 0, W, lin0, lin1,
                                            tx, sx, [&](std::int64_t u, double w0, double w1) {
                                                for (int i = 0; i < n; ++i) {
                                                    double* m = moments[rows[i] - v0][u - u0][region];
                                                    m[0] += wv[i] * w0;
                                                    m[1] += wv[i] * w1;
                                                    m[2] += wv[i] * w0 * dy;
                                                    m[3] += wv[i] * w1 * dy;
                                                }
                                            });
                    });
                }
                for (std::int64_t v = std::max(v0, r0); v < std::min(v1, r1); ++v)
                    for (std::int64_t u = u0; u < u1; ++u) {
                        double* st = stencils.data() + std::size_t(index[std::size_t(v) * W + std::size_t(u)]) * kStencil;
                        for (int r = 0; r < layout.region_count(); ++r) {
                            const double* m = moments[v - v0][u - u0][r];
                            if (m[0] == 0.0 && m[1] == 0.0) continue;
                            for (int s = 0; s < kNeighbourhood; ++s) {
                                if (!(patch[r].used & (1u << s))) continue;
                                const std::int64_t ox = tx + (s & 3) - 1 - u, oy = ty + (s >> 2) - 1 - v;
                                if (ox < -kRadius || ox > kRadius || oy < -kRadius || oy > kRadius)
                                    throw std::logic_error("bixels: a display stencil reaches too far");
                                const double* c = patch[r].coeff[s];
                                st[(oy + kRadius) * (2 * kRadius + 1) + ox + kRadius] +=
                                    m[0] * c[0] + m[1] * c[1] + m[2] * c[2] + m[3] * c[3];
                            }
                        }
                    }
            }
        }
    };
    if (!tiles.empty())
        parallel_for(0, std::size_t(H), threads, 16,
                     [&](std::size_t r0, std::size_t r1) { assemble(std::int64_t(r0), std::int64_t(r1)); });

    // The stencils as sparse rows, without their zeros.
    starts_.reserve(pixels_.size() + 1);
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const int x = int(pixels_[i] % std::uint32_t(W)), y = int(pixels_[i] / std::uint32_t(W));
        for (int oy = -kRadius; oy <= kRadius; ++oy)
            for (int ox = -kRadius; ox <= kRadius; ++ox) {
                const double w = stencils[i * kStencil + std::size_t((oy + kRadius) * (2 * kRadius + 1) + ox + kRadius)];
                if (w == 0.0) continue;
                columns_.push_back(std::uint32_t((y + oy) * W + (x + ox)));
                weights_.push_back(w);
            }
        starts_.push_back(columns_.size());
    }
}

void DisplayOperator::apply(const float* in, int channels, float* out) const {
    const std::size_t C = std::size_t(channels);
    std::copy(in, in + std::size_t(width_) * height_ * C, out);
    for (std::size_t i = 0; i < rows(); ++i) {
        float* o = out + std::size_t(pixels_[i]) * C;
        for (std::size_t c = 0; c < C; ++c) {
            double sum = o[c];
            for (std::size_t e = starts_[i]; e < starts_[i + 1]; ++e)
                sum += weights_[e] * in[std::size_t(columns_[e]) * C + c];
            o[c] = float(sum);
        }
    }
}

}  // namespace bixels
