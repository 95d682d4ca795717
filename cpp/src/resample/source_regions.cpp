#include "resample/source_regions.hpp"

#include <algorithm>
#include <cmath>

#include "bixels/evaluate.hpp"
#include "bixels/tile.hpp"
#include "detail/union_find.hpp"

namespace bixels::resample {

SourceRegions::SourceRegions(const Image& img) : width_(img.width()) {
    const std::size_t n = img.sample_count();
    UnionFind regions(n);
    const int w = img.width(), h = img.height();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t v = std::size_t(y) * w + x;
            if (x + 1 < w && img.h_intact(x, y)) regions.join(v, v + 1);
            if (y + 1 < h && img.v_intact(x, y)) regions.join(v, v + std::size_t(w));
        }
    // Roots are the smallest index of their component, so one ascending pass numbers them.
    label_.resize(n);
    for (std::size_t v = 0; v < n; ++v) label_[v] = regions.find(v) == v ? count_++ : label_[regions.find(v)];
}

int SourceRegions::at(const Image& img, double px, double py) const {
    if (std::isnan(px) || std::isnan(py)) return -1;
    const TilePoint t = locate(img, px, py);
    const Region r = region_at(tile_geometry(img, t.tx, t.ty), t.dx, t.dy);
    int corner = 0;
    while (!(r.corners & (1u << corner))) ++corner;
    return of_sample(t.tx + kCornerDX[corner], t.ty + kCornerDY[corner]);
}

}  // namespace bixels::resample
