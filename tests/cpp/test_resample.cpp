#include <gtest/gtest.h>

#include <cmath>

#include "bixels/coordinate_map.hpp"
#include "bixels/error.hpp"
#include "bixels/resample.hpp"
#include "random_bixels.hpp"

using namespace bixels;

// A forward map that folds every boundary over the destination thousands of times cannot
// be followed by subdividing: the warp refuses it instead of exhausting memory.
TEST(Resample, BoundariesStretchedBeyondFollowingAreRefused) {
    const Image img = random_bixels(16, 16, 1, 7);
    const AffineMap inverse = AffineMap::identity();
    const FunctionMap folding(
        [](double* xy, std::size_t n) {
            for (std::size_t i = 0; i < 2 * n; ++i) xy[i] = std::fmod(std::abs(xy[i]) * 1e4, 63.0);
        },
        true);
    try {
        warp_bixels(img, inverse, &folding, 64, 64);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("stretches the boundaries too far"), std::string::npos) << e.what();
    }
}

// Segments mapped wholly outside the destination are not subdivided: a map that enlarges
// them enormously there costs nothing.
TEST(Resample, SegmentsOutsideTheDestinationAreNotSubdivided) {
    const Image img = random_bixels(16, 16, 1, 8);
    const AffineMap inverse = AffineMap::identity();
    const FunctionMap far_away(
        [](double* xy, std::size_t n) {
            for (std::size_t i = 0; i < 2 * n; ++i) xy[i] = 1e6 + xy[i] * 1e5;
        },
        true);
    ResizeReport report;
    const Image out = warp_bixels(img, inverse, &far_away, 32, 32, {}, &report);
    EXPECT_EQ(report.raster.tiles_used, 0);
    EXPECT_FALSE(out.has_boundaries());
}
