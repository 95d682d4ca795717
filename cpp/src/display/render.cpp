// Display (spec section 6). The output is the bilinear part (BilinearAxis: filtered exactly
// under the Area model, at the pixel centre under Paper) plus the residue filtered from the
// supersample grid. The bilinear part is separable: each sample row a worker meets is
// filtered horizontally once (BaseRows), and each output row combines a few of them. The
// residue is zero outside boundary tiles, so supersample rows are walked only across the
// boundary tiles of their tile row
// (BoundaryTiles), split there into runs of one region (TileLayout). Along a run the
// residue is linear in x, so each output pixel takes the run through two of the filter's
// running sums (FilterAxis::for_each_pixel) instead of supersample by supersample. Each
// worker owns a band of output rows; a supersample row feeds at most two output rows, so
// two accumulator rows carry the filter's vertical overlap.
#include "bixels/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/output_size.hpp"
#include "bixels/parallel.hpp"
#include "display/bilinear_axis.hpp"
#include "display/filter_axis.hpp"
#include "detail/output_forms.hpp"
#include "display/residue.hpp"

namespace bixels {

void check_render_options(const RenderOptions& opt) {
    if (!(opt.scale > 0.0) || !std::isfinite(opt.scale))
        throw Error("render scale must be positive and finite, got " + std::to_string(opt.scale));
    if (opt.supersample < 1 || opt.supersample > kMaxSupersample)
        throw Error("render supersample must lie in 1-" + std::to_string(kMaxSupersample) +
                    ", got " + std::to_string(opt.supersample));
    if (opt.threads < 0)
        throw Error("render threads must be 0 (all cores) or more, got " +
                    std::to_string(opt.threads));
    if (opt.filter != RenderFilter::Tent && opt.filter != RenderFilter::Box)
        throw Error("render filter must be Tent or Box");
    if (opt.model && *opt.model != DisplayModel::Area && *opt.model != DisplayModel::Paper)
        throw Error("render model must be Area or Paper");
}

namespace {

class Renderer {
public:
    Renderer(const Image& img, const RenderOptions& opt, const RenderRoi& roi)
        : img_(img), opt_(opt), roi_(roi),
          ax_(opt.scale, opt.supersample, opt.filter), ay_(opt.scale, opt.supersample, opt.filter),
          bx_(img.width(), opt.scale, opt.filter, display_model(img, opt), roi.x0, roi.x1),
          by_(img.height(), opt.scale, opt.filter, display_model(img, opt), roi.y0, roi.y1),
          sx_(img, true, ax_.first_supersample(roi.x0), ax_.end_supersample(roi.x1 - 1),
              [&](std::int64_t j) { return ax_.supersample_position(j); }),
          sy_(img, false, ay_.first_supersample(roi.y0), ay_.end_supersample(roi.y1 - 1),
              [&](std::int64_t k) { return ay_.supersample_position(k); }) {
        if (!opt.antialias || img.width() < 2 || img.height() < 2) return;
        tx0_ = sx_.cell.front();
        const int tx1 = sx_.cell.back() + 1;
        tiles_ = BoundaryTiles(img, tx0_, tx1, sy_.cell.front(), sy_.cell.back() + 1);
        tile_first_ = sx_.cell_starts(tx0_, tx1);
        ax_.unclamped_pixels(roi.x0, roi.x1, img.width(), lin0_, lin1_);
    }

    // Output rows [v0, v1) of the roi (absolute output rows) into out, the roi's row v0.
    void rows(int v0, int v1, float* out) const {
        const std::size_t row_floats = std::size_t(roi_.width()) * img_.channels();
        if (!opt_.antialias) return point_sampled_rows(v0, v1, out, row_floats);
        if (tiles_.empty()) {
            BaseRows base(*this);
            for (int v = v0; v < v1; ++v) finish_row(v, nullptr, base, out + (v - v0) * row_floats);
            return;
        }
        Workspace ws(*this);
        int next = v0;  // next row to finish
        for (std::int64_t k = ay_.first_supersample(v0); k < ay_.end_supersample(v1 - 1); ++k) {
            const int ph = ay_.phase_of(k);
            const std::int64_t own = ay_.pixel_of(k), nb = own + ay_.neighbour_step(ph);
            const bool feeds_neighbour = ay_.neighbour_weight(ph) > 0.0;
            const std::int64_t lowest = feeds_neighbour ? std::min(own, nb) : own;
            for (; next < v1 && next < lowest; ++next) ws.finish(next, out + (next - v0) * row_floats);
            Target targets[2];
            int n = 0;
            if (own >= v0 && own < v1) targets[n++] = {&ws.acc[own & 1], ay_.own_weight(ph)};
            if (feeds_neighbour && nb >= v0 && nb < v1)
                targets[n++] = {&ws.acc[nb & 1], ay_.neighbour_weight(ph)};
            if (n) supersample_row(ws, k, targets, n);
        }
        for (; next < v1; ++next) ws.finish(next, out + (next - v0) * row_floats);
    }

private:
    // Filtered residue of one output row over the roi's columns, with the touched window.
    struct Accumulator {
        std::vector<double> sum;
        std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = 0;  // output columns
    };
    struct Target {
        Accumulator* acc = nullptr;
        double weight = 0;
    };
    // A boundary tile of the current tile row, with the residue of each region as
    // coefficients of (1, dx, dy, dx dy) per channel.
    struct CachedTile {
        int row = -1;
        TileLayout layout;
    };

    // Sample rows filtered horizontally over the roi's columns, a ring of as many rows as
    // an output row reads, keyed by sample row.
    struct BaseRows {
        std::vector<double> values;  // slot-major, then roi columns, then channels
        std::vector<int> row;        // the sample row in each slot, -1: none
        std::vector<const double*> rows;  // the rows of the output row being finished

        explicit BaseRows(const Renderer& r)
            : values(std::size_t(r.by_.max_count()) * std::size_t(r.roi_.width()) * r.img_.channels()),
              row(std::size_t(r.by_.max_count()), -1), rows(row.size()) {}
    };

    // One worker's scratch, allocated once per band of rows.
    struct Workspace {
        const Renderer& r;
        Accumulator acc[2];
        BaseRows base;
        std::vector<CachedTile> tiles;
        std::vector<double> polys;

        explicit Workspace(const Renderer& rr)
            : r(rr), base(rr), tiles(std::size_t(rr.tiles_.longest_row())),
              polys(tiles.size() * kMaxResidueRegions * rr.img_.channels() * 4) {
            for (auto& a : acc) a.sum.assign(std::size_t(rr.roi_.width()) * rr.img_.channels(), 0.0);
        }
        double* column(Accumulator& a, std::int64_t u) const {
            return a.sum.data() + std::size_t(u - r.roi_.x0) * r.img_.channels();
        }
        void finish(int v, float* out) {
            Accumulator& a = acc[v & 1];
            if (a.lo >= a.hi) return r.finish_row(v, nullptr, base, out);
            r.finish_row(v, &a, base, out);
            std::fill(column(a, a.lo), column(a, a.hi), 0.0);
            a.lo = std::numeric_limits<std::int64_t>::max();
            a.hi = 0;
        }
    };

    // A sample of weight zero is not read, so that a NaN or infinite neighbour cannot reach
    // a pixel whose footprint (or centre) only touches it.
    static double term(double w, double v) { return w != 0.0 ? w * v : 0.0; }

    // Sample row j filtered horizontally: sum_i wx[u][i] S(i, j) for the roi's columns u.
    const double* base_row(BaseRows& base, int j) const {
        const std::size_t C = std::size_t(img_.channels()), width = std::size_t(roi_.width());
        const std::size_t slot = std::size_t(j) % base.row.size();
        double* h = base.values.data() + slot * width * C;
        if (base.row[slot] == j) return h;
        base.row[slot] = j;
        const float* samples = img_.sample(0, j);
        for (int u = roi_.x0; u < roi_.x1; ++u, h += C) {
            const float* s = samples + std::size_t(bx_.first(u)) * C;
            const double* w = bx_.weights(u);
            const int n = bx_.count(u);
            for (std::size_t c = 0; c < C; ++c) {
                double sum = 0.0;
                for (int i = 0; i < n; ++i) sum += term(w[i], s[std::size_t(i) * C + c]);
                h[c] = sum;
            }
        }
        return base.values.data() + slot * width * C;
    }

    // The bilinear part of row v, plus the accumulated residue if any.
    void finish_row(int v, const Accumulator* acc, BaseRows& base, float* out) const {
        const std::size_t C = std::size_t(img_.channels());
        const int first = by_.first(v), n = by_.count(v);
        const double* wy = by_.weights(v);
        for (int t = 0; t < n; ++t) base.rows[std::size_t(t)] = base_row(base, first + t);
        const std::int64_t lo = acc ? acc->lo : 0, hi = acc ? acc->hi : 0;
        for (int u = roi_.x0; u < roi_.x1; ++u) {
            const std::size_t e = std::size_t(u - roi_.x0) * C;
            float* o = out + e;
            const double* s = u >= lo && u < hi ? acc->sum.data() + e : nullptr;
            for (std::size_t c = 0; c < C; ++c) {
                double bilinear = 0.0;
                for (int t = 0; t < n; ++t) bilinear += term(wy[t], base.rows[std::size_t(t)][e + c]);
                o[c] = float(s ? bilinear + s[c] : bilinear);
            }
        }
    }

    void point_sampled_rows(int v0, int v1, float* out, std::size_t row_floats) const {
        const int C = img_.channels();
        for (int v = v0; v < v1; ++v) {
            const double y = ay_.pixel_centre(v);
            float* o = out + (v - v0) * row_floats;
            for (int u = roi_.x0; u < roi_.x1; ++u)
                evaluate(img_, ax_.pixel_centre(u), y, o + std::size_t(u - roi_.x0) * C);
        }
    }

    // The tile in cache slot `slot`, its layout and region residues computed on first use
    // in this tile row.
    const TileLayout& cached_tile(Workspace& ws, std::size_t slot, int tx, int ty) const {
        CachedTile& t = ws.tiles[slot];
        if (t.row == ty) return t.layout;
        t.row = ty;
        t.layout = TileLayout(tile_geometry(img_, tx, ty));
        for (int i = 0; i < t.layout.region_count(); ++i)
            residue_polynomial(img_, tx, ty, t.layout.geometry(), t.layout.region(i),
                               region_poly(ws, slot, i));
        return t.layout;
    }
    double* region_poly(Workspace& ws, std::size_t slot, int region) const {
        const std::size_t C = std::size_t(img_.channels());
        return ws.polys.data() + (slot * kMaxResidueRegions + std::size_t(region)) * C * 4;
    }

    // Supersample row k across the boundary tiles of its tile row, into the target rows.
    void supersample_row(Workspace& ws, std::int64_t k, const Target* targets, int n_targets) const {
        const std::size_t ki = std::size_t(k - sy_.first);
        const int ty = sy_.cell[ki];
        if (!tiles_.row_has_boundaries(ty)) return;
        const double dy = sy_.frac[ki];
        const int C = img_.channels();
        const int* begin = tiles_.row_begin(ty);
        for (const int* it = begin; it != tiles_.row_end(ty); ++it) {
            const int tx = *it;
            const std::size_t jb = tile_first_[tx - tx0_], je = tile_first_[tx - tx0_ + 1];
            if (jb == je) continue;
            const std::size_t slot = std::size_t(it - begin);
            cached_tile(ws, slot, tx, ty)
                .for_each_run(dy, sx_.frac.data(), jb, je, [&](std::size_t a, std::size_t b, int region) {
                    const double* p = region_poly(ws, slot, region);
                    for (int c0 = 0; c0 < C; c0 += kChannelBlock)
                        run(ws, a, b, p, dy, tx, c0, std::min(kChannelBlock, C - c0), targets, n_targets);
                });
            const std::int64_t u_lo = ax_.pixel_of(sx_.first + std::int64_t(jb)) - 1;
            const std::int64_t u_hi = ax_.pixel_of(sx_.first + std::int64_t(je) - 1) + 2;
            for (int t = 0; t < n_targets; ++t) {
                Accumulator& a = *targets[t].acc;
                a.lo = std::min(a.lo, std::max<std::int64_t>(u_lo, roi_.x0));
                a.hi = std::max(a.hi, std::min<std::int64_t>(u_hi, roi_.x1));
            }
        }
    }

    // One run of supersample columns [a, b) in one region, channels [c0, c0 + nc), where
    // the residue is alpha + beta dx.
    static constexpr int kChannelBlock = 16;  // channels per pass, so scratch is on the stack
    void run(Workspace& ws, std::size_t a, std::size_t b, const double* poly, double dy, int tx,
             int c0, int nc, const Target* targets, int n_targets) const {
        switch (nc) {  // the common channel counts as constants, for tight inner loops
            case 1: return run_channels<1>(ws, a, b, poly, dy, tx, c0, nc, targets, n_targets);
            case 3: return run_channels<3>(ws, a, b, poly, dy, tx, c0, nc, targets, n_targets);
            case 4: return run_channels<4>(ws, a, b, poly, dy, tx, c0, nc, targets, n_targets);
            default: return run_channels<0>(ws, a, b, poly, dy, tx, c0, nc, targets, n_targets);
        }
    }
    template <int kN>  // kN channels, or nc when 0
    void run_channels(Workspace& ws, std::size_t a, std::size_t b, const double* poly, double dy,
                      int tx, int c0, int nc, const Target* targets, int n_targets) const {
        const int n = kN ? kN : nc;
        double alpha[kChannelBlock], beta[kChannelBlock], value[kChannelBlock];
        for (int c = 0; c < n; ++c) {
            const double* pc = poly + (c0 + c) * 4;
            alpha[c] = pc[0] + pc[2] * dy;
            beta[c] = pc[1] + pc[3] * dy;
        }
        // The first target's weight folds into alpha and beta, the second's relative to it.
        const std::size_t C = std::size_t(img_.channels());
        double* row0 = ws.column(*targets[0].acc, roi_.x0) + c0;
        double* row1 = n_targets > 1 ? ws.column(*targets[1].acc, roi_.x0) + c0 : nullptr;
        const double w_first = targets[0].weight, w_second = n_targets > 1 ? targets[1].weight / w_first : 0.0;
        for (int c = 0; c < n; ++c) {
            alpha[c] *= w_first;
            beta[c] *= w_first;
        }
        ax_.for_each_pixel(sx_.first + std::int64_t(a), sx_.first + std::int64_t(b), roi_.x0, roi_.x1,
                           lin0_, lin1_, tx, sx_, [&](std::int64_t u, double w0, double w1) {
                               for (int c = 0; c < n; ++c) value[c] = alpha[c] * w0 + beta[c] * w1;
                               double* h0 = row0 + std::size_t(u - roi_.x0) * C;
                               for (int c = 0; c < n; ++c) h0[c] += value[c];
                               if (!row1) return;
                               double* h1 = row1 + std::size_t(u - roi_.x0) * C;
                               for (int c = 0; c < n; ++c) h1[c] += w_second * value[c];
                           });
    }

    const Image& img_;
    RenderOptions opt_;
    RenderRoi roi_;
    FilterAxis ax_, ay_;
    BilinearAxis bx_, by_;  // the bilinear part's weights for the roi's columns and rows
    AxisCells sx_, sy_;  // the supersample columns and rows feeding them
    BoundaryTiles tiles_;
    int tx0_ = 0;
    std::vector<std::size_t> tile_first_;  // per tile column from tx0_: its first entry of sx_
    std::int64_t lin0_ = 0, lin1_ = 0;     // columns whose footprint is not clamped
};

}  // namespace

void render_size(const Image& img, double scale, int& width, int& height) {
    width = scaled_size(img.width(), scale, "render");
    height = scaled_size(img.height(), scale, "render");
}

void check_roi_inside(const RenderRoi& roi, int width, int height, const char* operation) {
    if (roi.x0 < 0 || roi.y0 < 0 || roi.x1 > width || roi.y1 > height || roi.x0 >= roi.x1 ||
        roi.y0 >= roi.y1)
        throw Error(std::string(operation) + " roi (x0, y0, x1, y1) = (" + std::to_string(roi.x0) +
                    ", " + std::to_string(roi.y0) + ", " + std::to_string(roi.x1) + ", " +
                    std::to_string(roi.y1) + ") must be a non-empty window inside the output of " +
                    std::to_string(width) + " x " + std::to_string(height) + " pixels");
}

void check_render_roi(const Image& img, double scale, const RenderRoi& roi) {
    int width, height;
    render_size(img, scale, width, height);
    check_roi_inside(roi, width, height, "render");
}

void render(float* out, const Image& img, const RenderOptions& opt, const RenderRoi& roi) {
    check_render_options(opt);
    check_render_roi(img, opt.scale, roi);
    const Renderer r(img, opt, roi);
    const std::size_t row_floats = std::size_t(roi.width()) * img.channels();
    parallel_for(std::size_t(roi.y0), std::size_t(roi.y1), opt.threads, 8,
                 [&](std::size_t v0, std::size_t v1) {
                     r.rows(int(v0), int(v1), out + (v0 - roi.y0) * row_floats);
                 });
}

std::vector<float> render(const Image& img, const RenderOptions& opt) {
    int width, height;
    render_size(img, opt.scale, width, height);
    return whole_output(width, height, img.channels(), "render",
                        [&](const RenderRoi& roi, float* data) { render(data, img, opt, roi); });
}

void render_strips(const Image& img, const RenderOptions& opt, int strip_rows,
                   const std::function<void(int y0, int rows, const float* data)>& sink) {
    check_render_options(opt);
    int width, height;
    render_size(img, opt.scale, width, height);
    output_in_strips(width, height, img.channels(), strip_rows, "render",
                     [&](const RenderRoi& roi, float* data) { render(data, img, opt, roi); }, sink);
}

}  // namespace bixels
