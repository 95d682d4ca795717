#include <gtest/gtest.h>

#include <cmath>

#include "bixels/coordinate_map.hpp"
#include "bixels/error.hpp"
#include "bixels/render.hpp"
#include "bixels/warp.hpp"
#include "random_bixels.hpp"

using namespace bixels;

namespace {

WarpOptions options_for(const Image& img, double scale) {
    WarpOptions opt;
    opt.display.scale = scale;
    opt.width = img.width();
    opt.height = img.height();
    return opt;
}

}  // namespace

TEST(Warp, IdentityIsRender) {
    const Image img = random_bixels(11, 9, 3, 4);
    for (double scale : {1.0, 2.5, 0.6}) {
        WarpOptions opt = options_for(img, scale);
        opt.display.model = DisplayModel::Paper;
        const std::vector<float> rendered = render(img, opt.display);
        const std::vector<float> warped = warp(img, AffineMap::identity(), opt);
        ASSERT_EQ(warped.size(), rendered.size());
        for (std::size_t i = 0; i < warped.size(); ++i) EXPECT_NEAR(warped[i], rendered[i], 2e-6);
    }
}

// Under the Area model warp filters the bilinear part from its supersamples, render
// exactly: the two agree where no supersample slice straddles a sample line (the box at
// whole scales, q even), and to the midpoint rule's error elsewhere.
TEST(Warp, IdentityIsRenderUnderTheAreaModel) {
    const Image img = random_bixels(11, 9, 3, 4);
    for (double scale : {1.0, 2.0, 2.5, 0.6}) {
        WarpOptions opt = options_for(img, scale);
        opt.display.model = DisplayModel::Area;
        const std::vector<float> rendered = render(img, opt.display);
        const std::vector<float> warped = warp(img, AffineMap::identity(), opt);
        ASSERT_EQ(warped.size(), rendered.size());
        const double tolerance = scale == std::round(scale) ? 2e-6 : 0.02;
        for (std::size_t i = 0; i < warped.size(); ++i) EXPECT_NEAR(warped[i], rendered[i], tolerance);
    }
}

TEST(Warp, MapsThatAreNotThreadSafeGiveTheSameResult) {
    const Image img = random_bixels(12, 10, 2, 5);
    WarpOptions opt = options_for(img, 3.0);
    opt.display.threads = 2;
    const AffineMap turn({0.9, -0.4, 3.1, 0.4, 0.9, -2.3});
    const FunctionMap batched([&](double* xy, std::size_t n) { turn.apply(xy, n); }, false);
    EXPECT_EQ(warp(img, batched, opt), warp(img, turn, opt));
}

TEST(Warp, StripsEqualTheWholeWarp) {
    const Image img = random_bixels(10, 8, 1, 6);
    WarpOptions opt = options_for(img, 2.2);
    opt.background = {0.5f};
    const AffineMap shift({1, 0, 1.5, 0, 1, -0.75});
    const std::vector<float> whole = warp(img, shift, opt);
    std::vector<float> joined;
    warp_strips(img, shift, opt, 3, [&](int, int rows, const float* data) {
        joined.insert(joined.end(), data, data + std::size_t(rows) * 22);
    });
    EXPECT_EQ(joined, whole);
}

TEST(Warp, NonFiniteSourcePointsAndBadOptionsThrow) {
    const Image img = random_bixels(6, 6, 1, 7);
    const FunctionMap nan_map([](double* xy, std::size_t n) { for (std::size_t i = 0; i < 2 * n; ++i) xy[i] = NAN; },
                              true);
    EXPECT_THROW(warp(img, nan_map, options_for(img, 1.0)), Error);
    WarpOptions opt = options_for(img, 1.0);
    opt.width = 0;
    EXPECT_THROW(warp(img, AffineMap::identity(), opt), Error);
    opt = options_for(img, 1.0);
    opt.background = {1.0f, 2.0f};
    EXPECT_THROW(warp(img, AffineMap::identity(), opt), Error);
    opt = options_for(img, 1.0);
    EXPECT_THROW(warp(nullptr, img, AffineMap::identity(), opt, RenderRoi{0, 0, 7, 6}), Error);
}
