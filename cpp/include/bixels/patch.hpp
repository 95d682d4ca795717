// Patch functions (spec section 5). Every region's patch is bilinear,
// P(dx, dy) = sum_n  sample_n * (coeff[n] . [1, dx, dy, dx*dy]),
// over the 4 x 4 samples around the tile (offsets -1..2 from its origin). The coefficient
// rows are the paper's V' . T . W, built from the spec's corner and pseudo-corner rules.
#pragma once

#include <cstdint>

#include "bixels/tile.hpp"

namespace bixels {

constexpr int kNeighbourhood = 16;
// Index of the sample at offset (ox, oy), each in -1..2, from the tile origin.
constexpr int neighbour_index(int ox, int oy) { return (oy + 1) * 4 + (ox + 1); }

struct PatchMatrix {
    double coeff[kNeighbourhood][4];
    std::uint16_t used = 0;  // bit n set when row n may be non-zero
};

// The patch of `region` in tile (tx, ty), whose geometry is `g`.
void build_patch(const Image& img, int tx, int ty, const TileGeometry& g, const Region& region,
                 PatchMatrix& out);

// Weight of each neighbourhood sample at tile-local (dx, dy).
inline void patch_weights(const PatchMatrix& m, double dx, double dy, double w[kNeighbourhood]) {
    const double dxdy = dx * dy;
    for (int n = 0; n < kNeighbourhood; ++n) {
        const double* c = m.coeff[n];
        w[n] = c[0] + c[1] * dx + c[2] * dy + c[3] * dxdy;
    }
}

}  // namespace bixels
