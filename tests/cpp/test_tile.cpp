#include <gtest/gtest.h>

#include "bixels/error.hpp"
#include "bixels/tile.hpp"

using namespace bixels;

namespace {

// 4 x 4 samples, every boundary point at tile-local (i, j) = (3, 3) -> (0.4375, 0.4375).
Image grid_with_points() {
    Image img(4, 4, 1);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) img.set_code(x, y, Code::make(true, true, 3, 3));
    return img;
}

void cut_h(Image& img, int x, int y) {
    const Code c = img.code(x, y);
    img.set_code(x, y, Code::make(c.v_intact(), false, c.i(), c.j()));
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
    img.set_code(1, 0, Code::make(true, true, 7, 0));
    cut_h(img, 1, 1);  // side AB of tile (1, 1)
    const TileGeometry g = tile_geometry(img, 1, 1);
    EXPECT_EQ(g.cut_sides, 1u << kAB);
    // From (0.4375, 0.4375) to (0.9375, -0.9375): y = 0 at t = 0.4375 / 1.375.
    const double t = 0.4375 / 1.375;
    EXPECT_NEAR(g.crossing[kAB], 0.4375 + t * 0.5, 1e-12);
}

TEST(Tile, SegmentsLeavingTheTileGridArePerpendicular) {
    Image img = grid_with_points();
    img.set_code(2, 0, Code::make(true, false, 6, 1));  // side AB of tile (2, 0), on the top row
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
    EXPECT_THROW(Image(2, 2, 1, std::vector<float>(3), {}), Error);
    EXPECT_THROW(Image(2, 2, 1, std::vector<float>(4), std::vector<std::uint8_t>(3)), Error);
    EXPECT_THROW(Image(1 << 30, 1 << 30, 4), Error);
}
