#include "display/residue.hpp"

#include <algorithm>
#include <utility>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bixels {

BoundaryTiles::BoundaryTiles(const Image& img, int tx0, int tx1, int ty0, int ty1) : ty0_(ty0) {
    offsets_.assign(std::size_t(std::max(ty1 - ty0, 0)) + 1, 0);
    const CodeGrid& codes = img.codes();
    for (int ty = ty0; ty < ty1; ++ty) {
        const std::size_t before = columns_.size();
        for (int tx = tx0; tx < tx1; ++tx)
            if (tile_has_cut(codes, tx, ty)) columns_.push_back(tx);
        offsets_[ty - ty0 + 1] = columns_.size();
        longest_ = std::max(longest_, int(columns_.size() - before));
    }
}

void residue_patch(const Image& img, int tx, int ty, const TileGeometry& g, const Region& r,
                   PatchMatrix& out) {
    // Each corner's bilinear weight over [1, dx, dy, dx dy].
    static constexpr double kBilinear[4][4] = {
        {1, -1, -1, 1}, {0, 1, 0, -1}, {0, 0, 0, 1}, {0, 0, 1, -1}};
    build_patch(img, tx, ty, g, r, out);
    for (int k = 0; k < 4; ++k) {
        const int n = neighbour_index(kCornerDX[k], kCornerDY[k]);
        for (int b = 0; b < 4; ++b) out.coeff[n][b] -= kBilinear[k][b];
        out.used |= std::uint16_t(1u << n);
    }
}

void residue_polynomial(const Image& img, int tx, int ty, const TileGeometry& g, const Region& r,
                        double* poly) {
    PatchMatrix m;
    residue_patch(img, tx, ty, g, r, m);
    const int C = img.channels();
    std::fill(poly, poly + C * 4, 0.0);
    for (int n = 0; n < kNeighbourhood; ++n) {
        if (!(m.used & (1u << n))) continue;
        const float* s = img.sample(tx + (n & 3) - 1, ty + (n >> 2) - 1);
        for (int ch = 0; ch < C; ++ch)
            for (int b = 0; b < 4; ++b) poly[ch * 4 + b] += m.coeff[n][b] * s[ch];
    }
}

int TileLayout::region_index(const Region& r) {
    if (residue_free(r)) return -1;
    for (int i = 0; i < regions_; ++i)
        if (region_key(region_[i]) == region_key(r)) return i;
    region_[regions_] = r;
    return regions_++;
}

TileLayout::TileLayout(const TileGeometry& g) : g_(g) {
    // The lines splitting the tile, as x = a + b dy over their dy range [y0, y1].
    double la[kMaxCuts], lb[kMaxCuts], ly0[kMaxCuts], ly1[kMaxCuts];
    int lines = 0;
    double bounds[kMaxCuts + 1];
    int n_bounds = 0;
    bounds[n_bounds++] = g.bpy;
    for (int side = 0; side < 4; ++side) {
        if (!(g.cut_sides & (1u << side))) continue;
        double cx, cy;
        perimeter_point(g.crossing[side], cx, cy);
        if (cy == g.bpy) continue;  // along a row: never crosses one
        lb[lines] = (cx - g.bpx) / (cy - g.bpy);
        la[lines] = g.bpx - g.bpy * lb[lines];
        ly0[lines] = std::min(cy, g.bpy);
        ly1[lines] = std::max(cy, g.bpy);
        ++lines;
        if (side == kBC || side == kDA) bounds[n_bounds++] = cy;
    }
    if (is_dangling_end(g.cut_count) && (g.cut_sides & ((1u << kBC) | (1u << kDA)))) {
        la[lines] = g.bpx;
        lb[lines] = 0.0;
        ly0[lines] = 0.0;
        ly1[lines] = 1.0;
        ++lines;
    }
    for (int i = 1; i < n_bounds; ++i)  // insertion sort: at most five
        for (int k = i; k > 0 && bounds[k] < bounds[k - 1]; --k) std::swap(bounds[k], bounds[k - 1]);
    n_bounds = int(std::unique(bounds, bounds + n_bounds) - bounds);

    // Band 0 starts below every row; each band is classified at its middle row.
    for (int k = 0; k <= n_bounds; ++k) {
        Band& band = band_[bands_++];
        band.lo = k == 0 ? -std::numeric_limits<double>::infinity() : bounds[k - 1];
        const double lo = k == 0 ? 0.0 : bounds[k - 1], hi = k == n_bounds ? 1.0 : bounds[k];
        const double dy = 0.5 * (lo + hi);
        double x[kMaxCuts];
        for (int i = 0; i < lines; ++i) {
            if (dy < ly0[i] || dy > ly1[i]) continue;
            int at = band.cuts++;
            x[at] = la[i] + lb[i] * dy;
            band.a[at] = la[i];
            band.b[at] = lb[i];
            for (; at > 0 && x[at] < x[at - 1]; --at) {  // keep the cuts ordered at dy
                std::swap(x[at], x[at - 1]);
                std::swap(band.a[at], band.a[at - 1]);
                std::swap(band.b[at], band.b[at - 1]);
            }
        }
        for (int i = 0; i <= band.cuts; ++i) {
            const double x0 = i == 0 ? 0.0 : x[i - 1], x1 = i == band.cuts ? 1.0 : x[i];
            band.region[i] = region_index(region_at(g, 0.5 * (x0 + x1), dy));
        }
    }
}

int TileLayout::index_of(const Region& r) const {
    if (residue_free(r)) return -1;
    for (int i = 0; i < regions_; ++i)
        if (region_key(region_[i]) == region_key(r)) return i;
    throw std::logic_error("bixels: a tile region missing from its layout");
}

bool TileLayout::on_band_edge(double dy) const {
    for (int k = 1; k < bands_; ++k)
        if (std::abs(dy - band_[k].lo) <= kTie) return true;
    return false;
}

}  // namespace bixels
