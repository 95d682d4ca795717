// The residue (spec section 6): the bixel image minus its boundary-free bilinear
// interpolation. It is zero in every tile without a cut side, and bilinear in each region
// of the others. Shared by the renderer and the display operator, which must sample it
// identically for make to invert render exactly.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "bixels/image.hpp"
#include "bixels/patch.hpp"
#include "bixels/tile.hpp"

namespace bixels {

// The tiles with a cut side in the window [tx0, tx1) x [ty0, ty1) of the tile grid, row by
// row: one scan of the codes, so that a render skips every other tile at no cost.
class BoundaryTiles {
public:
    BoundaryTiles() = default;  // no tiles
    BoundaryTiles(const Image& img, int tx0, int tx1, int ty0, int ty1);
    // Columns of the boundary tiles of tile row ty (inside the window), ascending.
    const int* row_begin(int ty) const { return columns_.data() + offsets_[ty - ty0_]; }
    const int* row_end(int ty) const { return columns_.data() + offsets_[ty - ty0_ + 1]; }
    // True when tile row ty is in the window and holds a boundary tile.
    bool row_has_boundaries(int ty) const {
        const long r = long(ty) - ty0_;
        return r >= 0 && r + 1 < long(offsets_.size()) && offsets_[r] != offsets_[r + 1];
    }
    int longest_row() const { return longest_; }
    bool empty() const { return columns_.empty(); }

private:
    int ty0_ = 0;
    std::vector<std::size_t> offsets_{0};
    std::vector<int> columns_;
    int longest_ = 0;
};

// Regions whose patch is the tile's bilinear patch: their residue is exactly zero.
inline bool residue_free(const Region& r) { return !r.dangling && r.corners == kAllCorners; }
// A small integer naming a region of a tile: sectors by their corners, dangling parts by
// the corner they hold.
inline int region_key(const Region& r) { return r.dangling ? 16 + r.corner : int(r.corners); }
constexpr int kMaxResidueRegions = 4;  // sectors, or the two near parts of a dangling end

// The residue of a region as a patch: build_patch minus the bilinear patch of the tile.
void residue_patch(const Image& img, int tx, int ty, const TileGeometry& g, const Region& r,
                   PatchMatrix& out);
// The residue of a region as polynomials: per channel c, poly[c * 4 + b] weighs the
// terms (1, dx, dy, dx dy) of tile-local coordinates. Render and warp both read it.
void residue_polynomial(const Image& img, int tx, int ty, const TileGeometry& g, const Region& r,
                        double* poly);

// A boundary tile's regions and how they lie along lines of constant local dy. Along
// such a line the region changes where the line crosses a segment from the boundary point
// (or a dangling end's vertical joint line). Between the rows through the boundary point
// and through the segments' ends on the vertical sides, the order of those crossings and
// the regions between them stay the same: the tile is cut into at most six bands, each
// classified once with region_at, and a row costs a few multiply-adds. Points exactly on
// a cut, and rows exactly on a band's edge, are classified one by one with region_at, so
// every point gets the region evaluate() gives it.
class TileLayout {
public:
    static constexpr int kMaxCuts = 5;
    TileLayout() = default;
    explicit TileLayout(const TileGeometry& g);

    const TileGeometry& geometry() const { return g_; }
    // The distinct regions of the tile with a non-zero residue.
    int region_count() const { return regions_; }
    const Region& region(int i) const { return region_[i]; }

    // Splits the supersample columns [jb, je) of this tile along the row dy into runs of
    // one region, calling f(a, b, region index) for each run [a, b) with a non-zero residue.
    // local_x[j] is column j's local x, non-decreasing.
    template <class F>
    void for_each_run(double dy, const double* local_x, std::size_t jb, std::size_t je, F&& f) const;

private:
    static constexpr double kTie = 1e-12;  // closer than this to a cut: classify alone
    struct Band {
        double lo = 0;  // the band covers dy in [lo, next band's lo)
        int cuts = 0;
        double a[kMaxCuts], b[kMaxCuts];  // cut i lies at x = a + b dy
        int region[kMaxCuts + 1];          // region index between cuts, -1: zero residue
    };
    int band_of(double dy) const {
        int k = bands_ - 1;
        while (k > 0 && dy < band_[k].lo) --k;
        return k;
    }
    int region_index(const Region& r);  // adds r when new
    int index_of(const Region& r) const;
    bool on_band_edge(double dy) const;

    TileGeometry g_;
    int bands_ = 0;
    Band band_[kMaxCuts + 1];
    int regions_ = 0;
    Region region_[kMaxCuts + 1];
};

template <class F>
void TileLayout::for_each_run(double dy, const double* local_x, std::size_t jb, std::size_t je,
                              F&& f) const {
    // Adjacent pieces of one region join into one run.
    std::size_t run_begin = jb;
    int run_region = -2;
    auto piece = [&](std::size_t a, std::size_t b, int region) {
        if (a == b) return;
        if (region != run_region) {
            if (run_region >= 0 && run_begin < a) f(run_begin, a, run_region);
            run_begin = a;
            run_region = region;
        }
    };
    auto alone = [&](std::size_t j) { piece(j, j + 1, index_of(region_at(g_, local_x[j], dy))); };
    if (on_band_edge(dy)) {
        for (std::size_t j = jb; j < je; ++j) alone(j);
    } else {
        const Band& band = band_[band_of(dy)];
        std::size_t j = jb;
        for (int i = 0; i <= band.cuts; ++i) {
            const std::size_t a = j;
            if (i == band.cuts) {
                j = je;
                piece(a, j, band.region[i]);
                break;
            }
            const double cut = band.a[i] + band.b[i] * dy;
            j = std::size_t(std::lower_bound(local_x + j, local_x + je, cut - kTie) - local_x);
            piece(a, j, band.region[i]);
            for (; j < je && local_x[j] <= cut + kTie; ++j) alone(j);
        }
    }
    if (run_region >= 0 && run_begin < je) f(run_begin, je, run_region);
}

}  // namespace bixels
