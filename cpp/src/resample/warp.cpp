// Warp display (warp.hpp). Render's supersample grid and filter (FilterAxis) are laid over
// the destination; each supersample is inverse-mapped on its own, so nothing of render's
// run structure survives a general map: the residue is evaluated point by point, in the
// same region polynomials render uses (residue_polynomial), and skipped at once in tiles
// without a cut. Under the model Paper the bilinear base is taken at the mapped centres;
// under Area the mapped footprint is no longer a box of the source grid, so the bilinear
// part is filtered from the same supersamples as the residue (every supersample then
// carries the whole bixel value). A
// supersample row feeds up to footprint_length() output rows, so each row's residue is
// filtered horizontally once, over its runs of non-zero values, and kept in a ring of that
// many rows, from which every output row it feeds takes it with its vertical weight.
#include "bixels/warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/output_size.hpp"
#include "bixels/parallel.hpp"
#include "bixels/tile.hpp"
#include "display/filter_axis.hpp"
#include "detail/output_forms.hpp"
#include "display/residue.hpp"

namespace bixels {

namespace {

// Mapped points per batch: thread-safe maps map a band per worker, others a batch of rows
// on the calling thread for all workers (fewer, larger calls into Python).
constexpr std::size_t kBandPoints = std::size_t(1) << 19;
constexpr std::size_t kBatchPoints = std::size_t(1) << 21;

void check_options(const Image& img, const WarpOptions& opt) {
    check_render_options(opt.display);
    if (!opt.background.empty()) {
        if (int(opt.background.size()) != img.channels())
            throw Error("warp background must have one value per channel (" +
                        std::to_string(img.channels()) + "), got " +
                        std::to_string(opt.background.size()));
        for (float b : opt.background)
            if (!std::isfinite(b)) throw Error("warp background values must be finite");
    }
}

std::string point_text(double x, double y) {
    return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

// The residue polynomials of the boundary tiles a worker meets, direct-mapped by tile:
// a slot per tile column (up to 1024) of four tile rows, so that the consecutive rows of
// supersamples crossing a tile row, however the map turns them, find its tiles again.
class TileCache {
public:
    explicit TileCache(const Image& img)
        : img_(img), floats_(std::size_t(img.channels()) * 4), column_bits_(0) {
        while (column_bits_ < 10 && (1 << column_bits_) < img.width() - 1) ++column_bits_;
        while (column_bits_ > 4 && (std::size_t(4) << column_bits_) * kMaxResidueRegions * floats_ > kMaxFloats)
            --column_bits_;  // many channels: fewer slots, a few MB at most
        slots_.resize(std::size_t(4) << column_bits_);
        polys_.resize(slots_.size() * kMaxResidueRegions * floats_);
    }

    // The polynomial of the region holding local (dx, dy) of cut tile (tx, ty), or
    // nullptr where the residue is zero.
    const double* polynomial(int tx, int ty, double dx, double dy) {
        const std::size_t index = (std::size_t(ty & 3) << column_bits_) |
                                  std::size_t(tx & ((1 << column_bits_) - 1));
        Slot& s = slots_[index];
        if (s.tx != tx || s.ty != ty) {
            s.tx = tx;
            s.ty = ty;
            s.geometry = tile_geometry(img_, tx, ty);
            s.regions = 0;
        }
        const Region r = region_at(s.geometry, dx, dy);
        if (residue_free(r)) return nullptr;
        const int key = region_key(r);
        double* polys = polys_.data() + index * kMaxResidueRegions * floats_;
        for (int i = 0; i < s.regions; ++i)
            if (s.key[i] == key) return polys + std::size_t(i) * floats_;
        if (s.regions == kMaxResidueRegions)
            throw std::logic_error("bixels: a tile with more residue regions than expected");
        double* poly = polys + std::size_t(s.regions) * floats_;
        residue_polynomial(img_, tx, ty, s.geometry, r, poly);
        s.key[s.regions++] = key;
        return poly;
    }

private:
    static constexpr std::size_t kMaxFloats = std::size_t(1) << 19;
    struct Slot {
        int tx = -1, ty = -1;
        TileGeometry geometry;
        int regions = 0;
        int key[kMaxResidueRegions] = {};
    };
    const Image& img_;
    std::size_t floats_;
    int column_bits_;
    std::vector<Slot> slots_;
    std::vector<double> polys_;
};

class Warper {
public:
    // Destination points of output rows [v0, v1) mapped to the source: the pixel centres
    // (rows x roi columns) and, when antialiased, the supersample grid feeding them.
    struct Points {
        int v0 = 0, v1 = 0;
        std::int64_t k0 = 0;  // supersample row of the grid's first row
        std::vector<double> centres, grid;
    };

    // One worker's scratch, allocated once per chunk of rows.
    struct Workspace {
        struct FilteredRow {  // a supersample row's residue filtered horizontally
            std::int64_t k = std::numeric_limits<std::int64_t>::min();
            std::int64_t lo = 0, hi = 0;  // output columns holding it; empty: zero residue
            std::vector<double> sum;
        };
        std::vector<FilteredRow> ring;
        std::vector<double> residue;  // one supersample row, per column `channels` values
        std::vector<std::pair<std::size_t, std::size_t>> runs;  // its columns [a, b) not zero
        std::vector<double> acc;      // one output row
        TileCache tiles;

        explicit Workspace(const Warper& w)
            : ring(std::size_t(w.ay_.footprint_length())),
              residue(w.opt_.display.antialias ? w.columns_.size() * w.channels_ : 0),
              acc(std::size_t(w.roi_.width()) * w.channels_), tiles(w.img_) {
            if (!w.opt_.display.antialias) ring.clear();
            runs.reserve(w.columns_.size() / 2 + 1);
            for (auto& r : ring) r.sum.assign(acc.size(), 0.0);
        }
    };

    Warper(const Image& img, const WarpOptions& opt, const RenderRoi& roi)
        : img_(img), opt_(opt), roi_(roi),
          ax_(opt.display.scale, opt.display.supersample, opt.display.filter),
          ay_(opt.display.scale, opt.display.supersample, opt.display.filter),
          area_(opt.display.antialias && display_model(img, opt.display) == DisplayModel::Area),
          background_(!opt.background.empty()),
          channels_(std::size_t(img.channels()) + (background_ ? 1 : 0)),
          has_tiles_(img.width() >= 2 && img.height() >= 2 && img.has_boundaries()) {
        if (!opt.display.antialias) return;
        j0_ = ax_.first_supersample(roi.x0);
        for (std::int64_t j = j0_; j < ax_.end_supersample(roi.x1 - 1); ++j)
            columns_.push_back(ax_.supersample_position(j));
    }

    // How many output rows to map at once for about `points` mapped points.
    int rows_per_batch(std::size_t points) const {
        const std::size_t q = std::size_t(ay_.supersample());
        const std::size_t per_row = std::size_t(roi_.width()) + q * columns_.size();
        return int(std::clamp<std::size_t>(points / per_row, 1, std::size_t(roi_.height())));
    }

    void map(const CoordinateMap& inverse, int v0, int v1, Points& pts) const {
        pts.v0 = v0;
        pts.v1 = v1;
        pts.centres.resize(std::size_t(v1 - v0) * std::size_t(roi_.width()) * 2);
        double* c = pts.centres.data();
        for (int v = v0; v < v1; ++v)
            for (int u = roi_.x0; u < roi_.x1; ++u) {
                *c++ = ax_.pixel_centre(u);
                *c++ = ay_.pixel_centre(v);
            }
        inverse.apply(pts.centres.data(), pts.centres.size() / 2);
        if (!opt_.display.antialias) return;
        pts.k0 = ay_.first_supersample(v0);
        const std::int64_t k1 = ay_.end_supersample(v1 - 1);
        pts.grid.resize(std::size_t(k1 - pts.k0) * columns_.size() * 2);
        double* g = pts.grid.data();
        for (std::int64_t k = pts.k0; k < k1; ++k) {
            const double y = ay_.supersample_position(k);
            for (double x : columns_) {
                *g++ = x;
                *g++ = y;
            }
        }
        inverse.apply(pts.grid.data(), pts.grid.size() / 2);
    }

    // Output rows [v0, v1), inside pts's rows, into out (the roi's row v0).
    void rows(const Points& pts, int v0, int v1, Workspace& ws, float* out) const {
        const std::size_t C = std::size_t(img_.channels()), W = std::size_t(roi_.width());
        for (int v = v0; v < v1; ++v, out += W * C) {
            const double* centres = pts.centres.data() + std::size_t(v - pts.v0) * W * 2;
            if (!opt_.display.antialias) {
                point_sampled_row(centres, v, out);
                continue;
            }
            std::int64_t lo = roi_.x1, hi = roi_.x0;  // columns of acc holding residue
            for (int t = 0; t < ay_.footprint_length(); ++t) {
                const auto& row = filtered_row(pts, ay_.first_supersample(v) + t, ws);
                if (row.lo >= row.hi) continue;
                const double w = ay_.footprint_weight(t);
                const std::size_t a = std::size_t(row.lo - roi_.x0) * channels_;
                const std::size_t b = std::size_t(row.hi - roi_.x0) * channels_;
                for (std::size_t i = a; i < b; ++i) ws.acc[i] += w * row.sum[i];
                lo = std::min(lo, row.lo);
                hi = std::max(hi, row.hi);
            }
            finish_row(centres, v, lo, hi, ws.acc.data(), out);
            if (lo < hi)
                std::fill(ws.acc.begin() + std::ptrdiff_t(std::size_t(lo - roi_.x0) * channels_),
                          ws.acc.begin() + std::ptrdiff_t(std::size_t(hi - roi_.x0) * channels_), 0.0);
        }
    }

private:
    using FilteredRow = Workspace::FilteredRow;

    const double* source(const double* p, double dest_x, double dest_y) const {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
            throw Error("warp: the inverse map took destination point " + point_text(dest_x, dest_y) +
                        " to the non-finite source point " + point_text(p[0], p[1]));
        return p;
    }
    bool outside(const double* p) const {
        return p[0] < -0.5 || p[1] < -0.5 || p[0] > img_.width() - 0.5 || p[1] > img_.height() - 0.5;
    }

    // Supersample row k's residue filtered horizontally: from the ring when already there
    // (a row's values depend on k alone, whichever batch mapped it).
    const FilteredRow& filtered_row(const Points& pts, std::int64_t k, Workspace& ws) const {
        const std::int64_t n = std::int64_t(ws.ring.size());
        FilteredRow& row = ws.ring[std::size_t(((k % n) + n) % n)];
        if (row.k == k) return row;
        row.k = k;
        row.lo = row.hi = 0;
        // The residue at each supersample of the row, in runs of non-zero values.
        const std::size_t nj = columns_.size();
        const double* g = pts.grid.data() + std::size_t(k - pts.k0) * nj * 2;
        const double dest_y = ay_.supersample_position(k);
        ws.runs.clear();
        for (std::size_t j = 0; j < nj; ++j) {
            if (!residue(source(g + 2 * j, columns_[j], dest_y), ws.tiles, ws.residue.data() + j * channels_))
                continue;
            if (!ws.runs.empty() && ws.runs.back().second == j)
                ++ws.runs.back().second;
            else
                ws.runs.push_back({j, j + 1});
        }
        if (ws.runs.empty()) return row;
        // Each output pixel whose footprint meets a run adds the run's part of its sum.
        auto first_pixel = [&](std::int64_t j) {
            return std::max<std::int64_t>(ax_.pixel_of(j - ax_.margin()), roi_.x0);
        };
        auto end_pixel = [&](std::int64_t j) {  // ceil division
            return std::min<std::int64_t>(-ax_.pixel_of(-(j + ax_.margin())), roi_.x1);
        };
        row.lo = first_pixel(j0_ + std::int64_t(ws.runs.front().first));
        row.hi = end_pixel(j0_ + std::int64_t(ws.runs.back().second));
        std::fill(row.sum.begin() + std::ptrdiff_t(std::size_t(row.lo - roi_.x0) * channels_),
                  row.sum.begin() + std::ptrdiff_t(std::size_t(row.hi - roi_.x0) * channels_), 0.0);
        const int len = ax_.footprint_length();
        for (const auto& [run_begin, run_end] : ws.runs) {
            const std::int64_t ja = j0_ + std::int64_t(run_begin), jb = j0_ + std::int64_t(run_end);
            for (std::int64_t u = first_pixel(ja); u < end_pixel(jb); ++u) {
                double* h = row.sum.data() + std::size_t(u - roi_.x0) * channels_;
                const std::int64_t base = ax_.first_supersample(u);
                const int t0 = int(std::max<std::int64_t>(0, ja - base));
                const int t1 = int(std::min<std::int64_t>(len, jb - base));
                for (int t = t0; t < t1; ++t) {
                    const double w = ax_.footprint_weight(t);
                    const double* r = ws.residue.data() + std::size_t(base + t - j0_) * channels_;
                    for (std::size_t c = 0; c < channels_; ++c) h[c] += w * r[c];
                }
            }
        }
        return row;
    }

    // What supersample p adds to the filter into r (channels_ values: the channels, then
    // with a background 1 when p is outside the image, else 0): the residue, or under the
    // Area model the whole bixel value; false, leaving r, where all are zero.
    bool residue(const double* p, TileCache& tiles, double* r) const {
        const int C = img_.channels();
        if (background_ && outside(p)) {
            std::fill(r, r + C, 0.0);
            r[C] = 1.0;
            return true;
        }
        if (!area_ && !has_tiles_) return false;  // no residue anywhere
        const TilePoint t = locate(img_, p[0], p[1]);
        if (area_) bilinear_at(img_, t, r);
        const double* poly = has_tiles_ && tile_has_cut(img_.codes(), t.tx, t.ty)
                                 ? tiles.polynomial(t.tx, t.ty, t.dx, t.dy) : nullptr;
        if (!poly && !area_) return false;
        for (int ch = 0; poly && ch < C; ++ch) {
            const double* pc = poly + ch * 4;
            const double value = (pc[0] + pc[2] * t.dy) + (pc[1] + pc[3] * t.dy) * t.dx;
            r[ch] = area_ ? r[ch] + value : value;
        }
        if (background_) r[C] = 0.0;
        return true;
    }

    // The bilinear base (Paper: at the mapped pixel centres of row v; Area: none, it is in
    // acc) plus the filtered values in acc over output columns [lo, hi); with a
    // background, the share outside shows it instead of the base.
    void finish_row(const double* centres, int v, std::int64_t lo, std::int64_t hi,
                    const double* acc, float* out) const {
        const int C = img_.channels();
        double base[kMaxBaseChannels];
        std::vector<double> wide(C > kMaxBaseChannels ? std::size_t(C) : 0);
        double* b = C > kMaxBaseChannels ? wide.data() : base;
        for (int u = roi_.x0; u < roi_.x1; ++u) {
            const std::size_t i = std::size_t(u - roi_.x0);
            const double* p = source(centres + 2 * i, ax_.pixel_centre(u), ay_.pixel_centre(v));
            if (area_) std::fill(b, b + C, 0.0);
            else bilinear_at(img_, locate(img_, p[0], p[1]), b);
            const double* s = u >= lo && u < hi ? acc + i * channels_ : nullptr;
            const double out_share = s && background_ ? s[C] : 0.0;
            float* o = out + i * std::size_t(C);
            for (int ch = 0; ch < C; ++ch) {
                const double value = s ? b[ch] + s[ch] : b[ch];
                o[ch] = float(out_share != 0.0 ? value - out_share * b[ch] + out_share * opt_.background[ch]
                                               : value);
            }
        }
    }

    void point_sampled_row(const double* centres, int v, float* out) const {
        const std::size_t C = std::size_t(img_.channels());
        for (int u = roi_.x0; u < roi_.x1; ++u) {
            const std::size_t i = std::size_t(u - roi_.x0);
            const double* p = source(centres + 2 * i, ax_.pixel_centre(u), ay_.pixel_centre(v));
            if (background_ && outside(p))
                std::copy(opt_.background.begin(), opt_.background.end(), out + i * C);
            else
                evaluate(img_, p[0], p[1], out + i * C);
        }
    }

    const Image& img_;
    const WarpOptions& opt_;
    RenderRoi roi_;
    FilterAxis ax_, ay_;
    static constexpr int kMaxBaseChannels = 16;  // on the stack; more channels allocate per row
    bool area_;             // the Area model: the bilinear part is filtered from the supersamples
    bool background_;
    std::size_t channels_;  // residue values per supersample: the channels, + 1 with a background
    bool has_tiles_;        // false when no supersample can have a residue
    std::int64_t j0_ = 0;   // the first supersample column feeding the roi
    std::vector<double> columns_;  // destination x of supersample columns j0_, j0_ + 1, ...
};

}  // namespace

void warp_size(const WarpOptions& opt, int& width, int& height) {
    if (opt.width < 1 || opt.height < 1)
        throw Error("warp destination size must be at least 1 x 1 samples, got " +
                    std::to_string(opt.width) + " x " + std::to_string(opt.height));
    width = scaled_size(opt.width, opt.display.scale, "warp");
    height = scaled_size(opt.height, opt.display.scale, "warp");
}

void warp(float* out, const Image& img, const CoordinateMap& inverse, const WarpOptions& opt,
          const RenderRoi& roi) {
    check_options(img, opt);
    int width, height;
    warp_size(opt, width, height);
    check_roi_inside(roi, width, height, "warp");
    const Warper w(img, opt, roi);
    const std::size_t row_floats = std::size_t(roi.width()) * img.channels();
    auto out_row = [&](std::size_t v) { return out + (v - std::size_t(roi.y0)) * row_floats; };
    const int threads = opt.display.threads;
    if (inverse.thread_safe()) {
        parallel_for(std::size_t(roi.y0), std::size_t(roi.y1), threads, 8,
                     [&](std::size_t v0, std::size_t v1) {
                         Warper::Points pts;
                         Warper::Workspace ws(w);
                         const std::size_t band = std::size_t(w.rows_per_batch(kBandPoints));
                         for (std::size_t a = v0; a < v1; a += band) {
                             const std::size_t b = std::min(v1, a + band);
                             w.map(inverse, int(a), int(b), pts);
                             w.rows(pts, int(a), int(b), ws, out_row(a));
                         }
                     });
        return;
    }
    Warper::Points pts;
    const std::size_t batch = std::size_t(w.rows_per_batch(kBatchPoints));
    for (std::size_t a = std::size_t(roi.y0); a < std::size_t(roi.y1); a += batch) {
        const std::size_t b = std::min(std::size_t(roi.y1), a + batch);
        w.map(inverse, int(a), int(b), pts);
        parallel_for(a, b, threads, 4, [&](std::size_t v0, std::size_t v1) {
            Warper::Workspace ws(w);
            w.rows(pts, int(v0), int(v1), ws, out_row(v0));
        });
    }
}

std::vector<float> warp(const Image& img, const CoordinateMap& inverse, const WarpOptions& opt) {
    int width, height;
    warp_size(opt, width, height);
    return whole_output(width, height, img.channels(), "warp",
                        [&](const RenderRoi& roi, float* data) { warp(data, img, inverse, opt, roi); });
}

void warp_strips(const Image& img, const CoordinateMap& inverse, const WarpOptions& opt,
                 int strip_rows,
                 const std::function<void(int y0, int rows, const float* data)>& sink) {
    check_options(img, opt);
    int width, height;
    warp_size(opt, width, height);
    output_in_strips(width, height, img.channels(), strip_rows, "warp",
                     [&](const RenderRoi& roi, float* data) { warp(data, img, inverse, opt, roi); }, sink);
}

}  // namespace bixels
