#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bixels/error.hpp"
#include "bixels/tile.hpp"
#include "boundary_oracle.hpp"
#include "random_bixels.hpp"

using namespace bixels;

namespace {

// 4 x 4 samples, every boundary point at tile-local (i, j) = (3, 3) -> (0.4375, 0.4375).
Image grid_with_points() {
    Image img(4, 4, 1);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) img.set_code(x, y, Code::make(true, true, 3, 3, 3));
    return img;
}

void cut_h(Image& img, int x, int y) {
    const Code c = img.code(x, y);
    img.set_code(x, y, Code::make(c.v_intact(), false, c.i(), c.j(), c.point_bits));
}

}  // namespace

TEST(Tile, NoCutSidesIsOneRegion) {
    const Image img = grid_with_points();
    const TileGeometry g = tile_geometry(img, 1, 1);
    EXPECT_EQ(g.cut_sides, 0u);
    EXPECT_EQ(region_at(g, 0.3, 0.8).corners, kAllCorners);
}

TEST(Tile, CrossingsFollowTheSegmentToTheNeighbourPoint) {
    Image img = grid_with_points();
    // Neighbour tile (1, 0) holds its point at (7, 0) -> (0.9375, 0.0625).
    img.set_code(1, 0, Code::make(true, true, 7, 0, 3));
    cut_h(img, 1, 1);  // side AB of tile (1, 1)
    const TileGeometry g = tile_geometry(img, 1, 1);
    EXPECT_EQ(g.cut_sides, 1u << kAB);
    // From (0.4375, 0.4375) to (0.9375, -0.9375): y = 0 at t = 0.4375 / 1.375.
    const double t = 0.4375 / 1.375;
    EXPECT_NEAR(g.crossing[kAB], 0.4375 + t * 0.5, 1e-12);
}

TEST(Tile, SegmentsLeavingTheTileGridArePerpendicular) {
    Image img = grid_with_points();
    img.set_code(2, 0, Code::make(true, false, 6, 1, 3));  // side AB of tile (2, 0), on the top row
    const TileGeometry g = tile_geometry(img, 2, 0);
    EXPECT_NEAR(g.crossing[kAB], 6.5 / 8, 1e-12);
}

TEST(Tile, OppositeCutsSplitIntoPairs) {
    Image img = grid_with_points();
    cut_h(img, 1, 1);
    cut_h(img, 1, 2);
    const TileGeometry g = tile_geometry(img, 1, 1);
    EXPECT_EQ(g.cut_count, 2);
    EXPECT_EQ(region_at(g, 0.1, 0.5).corners, (1u << kA) | (1u << kD));
    EXPECT_EQ(region_at(g, 0.9, 0.5).corners, (1u << kB) | (1u << kC));
}

TEST(Tile, DanglingEndSplitsOnlyTheNearHalf) {
    Image img = grid_with_points();
    cut_h(img, 1, 2);  // side CD of tile (1, 1) only
    const TileGeometry g = tile_geometry(img, 1, 1);
    const Region far = region_at(g, 0.9, 0.2);
    EXPECT_FALSE(far.dangling);
    EXPECT_EQ(far.corners, kAllCorners);
    const Region near_c = region_at(g, 0.9, 0.9);
    EXPECT_TRUE(near_c.dangling);
    EXPECT_EQ(near_c.side, kCD);
    EXPECT_EQ(near_c.corner, kC);
    EXPECT_EQ(region_at(g, 0.1, 0.9).corner, kD);
}

TEST(Image, RefusesEmptyAndMismatchedSizes) {
    EXPECT_THROW(Image(0, 3, 1), Error);
    EXPECT_THROW(Image(2, 2, 0), Error);
    EXPECT_THROW(Image(2, 2, 1, std::vector<float>(3), std::vector<std::uint8_t>{}), Error);
    EXPECT_THROW(Image(2, 2, 1, std::vector<float>(3), CodeGrid(2, 2)), Error);
    EXPECT_THROW(Image(2, 2, 1, std::vector<float>(4), std::vector<std::uint8_t>(3)), Error);
    EXPECT_THROW(Image(1 << 30, 1 << 30, 4), Error);
}

// Spec sections 2a and 3 for every p, against the oracle's own decoding: a tile's cut sides,
// its boundary point (i + 0.5) / 2^p, and where each cut side's segment (to the point across
// it, or perpendicular out of the tile grid) crosses the side.
TEST(Tile, GeometryFollowsTheCodesOfEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Image img = random_bixels(7, 6, 1, 90 + unsigned(p), p);
        const oracle::Codes codes(img.codes());
        const oracle::Cuts cuts = oracle::cuts_of(codes);
        const int tiles_x = img.width() - 1, tiles_y = img.height() - 1;
        int cut_tiles = 0;
        for (int ty = 0; ty < tiles_y; ++ty)
            for (int tx = 0; tx < tiles_x; ++tx) {
                SCOPED_TRACE("tile " + std::to_string(tx) + ", " + std::to_string(ty));
                const TileGeometry g = tile_geometry(img, tx, ty);
                const bool cut[4] = {cuts.h_cut(tx, ty), cuts.v_cut(tx + 1, ty), cuts.h_cut(tx, ty + 1),
                                     cuts.v_cut(tx, ty)};
                unsigned sides = 0;
                for (int k = 0; k < 4; ++k) sides |= unsigned(cut[k]) << k;
                EXPECT_EQ(g.cut_sides, sides);
                EXPECT_EQ(g.cut_count, oracle::tile_cut_count(cuts, tx, ty));
                if (!sides) continue;
                ++cut_tiles;
                const Point bp = oracle::boundary_point(codes, tx, ty);
                EXPECT_DOUBLE_EQ(g.bpx, bp.x - tx);
                EXPECT_DOUBLE_EQ(g.bpy, bp.y - ty);
                // The far end of each side's segment: the point across it, or out of the grid.
                const int across[4][2] = {{tx, ty - 1}, {tx + 1, ty}, {tx, ty + 1}, {tx - 1, ty}};
                for (int k = 0; k < 4; ++k) {
                    if (!cut[k]) continue;
                    const int ax = across[k][0], ay = across[k][1];
                    const bool inside = ax >= 0 && ay >= 0 && ax < tiles_x && ay < tiles_y;
                    double expected;
                    if (!inside) {
                        expected = k == kAB ? bp.x - tx : k == kBC ? 1 + (bp.y - ty) : k == kCD ? 3 - (bp.x - tx)
                                                                                             : 4 - (bp.y - ty);
                    } else {
                        const Point q = oracle::boundary_point(codes, ax, ay);
                        // Where the segment bp-q meets the side's line.
                        if (k == kAB || k == kCD) {
                            const double side_y = k == kAB ? ty : ty + 1;
                            const double x = bp.x + (side_y - bp.y) / (q.y - bp.y) * (q.x - bp.x) - tx;
                            expected = k == kAB ? x : 3 - x;
                        } else {
                            const double side_x = k == kBC ? tx + 1 : tx;
                            const double y = bp.y + (side_x - bp.x) / (q.x - bp.x) * (q.y - bp.y) - ty;
                            expected = k == kBC ? 1 + y : 4 - y;
                        }
                    }
                    EXPECT_NEAR(g.crossing[k], expected, 1e-12) << "side " << k;
                    // Strictly inside the side (spec section 3).
                    EXPECT_GT(g.crossing[k], k);
                    EXPECT_LT(g.crossing[k], k + 1);
                }
            }
        EXPECT_GT(cut_tiles, 15);
    }
}
