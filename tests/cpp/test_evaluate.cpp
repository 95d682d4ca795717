#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>
#include <algorithm>

#include "bixels/evaluate.hpp"
#include "bixels/render.hpp"
#include "bixels/tile.hpp"

using namespace bixels;

namespace {

// Random samples and codes of p point bits (the paper's byte unless told); without
// boundaries, V and H set and random point bits.
Image random_image(int w, int h, int c, unsigned seed, bool boundaries, int p = Code::kPaperPointBits) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-1, 1);
    std::uniform_int_distribution<int> code(0, int(Code::value_limit(p)) - 1);  // 0-255 for p = 3
    const int point_mask = (1 << (2 * p)) - 1;                                  // i and j: 63 for p = 3
    Image img(w, h, c, p);
    for (std::size_t k = 0; k < img.sample_count() * std::size_t(c); ++k) img.samples()[k] = value(rng);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            img.set_code(x, y,
                         Code(std::uint16_t(boundaries ? code(rng) : Code::no_boundary(p) | (code(rng) & point_mask)), p));
    return img;
}

bool all_finite(const std::vector<float>& v) {
    for (float x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

// evaluate equals evaluate_bilinear at `points` random points over and around a 9 x 7 x 3
// image.
void expect_bilinear(const Image& img, unsigned seed, int points) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 9);
    for (int k = 0; k < points; ++k) {
        const double x = u(rng), y = u(rng) * 0.75;
        float a[3], b[3];
        evaluate(img, x, y, a);
        evaluate_bilinear(img, x, y, b);
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], b[c]) << x << ", " << y;
    }
}

}  // namespace

TEST(Evaluate, BoundaryFreeEqualsBilinear) { expect_bilinear(random_image(9, 7, 3, 1, false), 2, 1000); }

TEST(Evaluate, InterpolatesSamplesWithBoundaries) {
    const Image img = random_image(8, 8, 2, 3, true);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            float v[2];
            evaluate(img, x, y, v);
            EXPECT_NEAR(v[0], img.sample(x, y)[0], 1e-6);
            EXPECT_NEAR(v[1], img.sample(x, y)[1], 1e-6);
        }
}

TEST(Evaluate, BatchOnManyThreadsEqualsOneThread) {
    const Image img = random_image(32, 32, 3, 4, true);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 31);
    std::vector<double> points(2 * 50000);
    for (auto& p : points) p = u(rng);
    EXPECT_EQ(evaluate(img, points, 1), evaluate(img, points, 4));
}

TEST(Evaluate, NanPointsGiveNan) {
    const Image img = random_image(3, 3, 1, 6, true);
    float v;
    evaluate(img, std::nan(""), 1.0, &v);
    EXPECT_TRUE(std::isnan(v));
}

TEST(Evaluate, PatchWeightsSumToOneWithoutExtrapolation) {
    // The whole-tile patch is a partition of unity.
    const Image img = random_image(4, 4, 1, 7, false);
    PatchMatrix m;
    const TilePoint t = patch_at(img, 1.3, 2.6, m);
    double w[kNeighbourhood], sum = 0;
    patch_weights(m, t.dx, t.dy, w);
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
}

// Without cut sides the point bits mean nothing: every p evaluates exactly bilinear.
TEST(Evaluate, BoundaryFreeEqualsBilinearForEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Image img = random_image(9, 7, 3, 10 + unsigned(p), false, p);
        ASSERT_EQ(img.point_bits(), p);
        ASSERT_FALSE(img.has_boundaries());
        expect_bilinear(img, 20 + unsigned(p), 300);
        // And so the same samples with every code 0 point bits render the same.
        Image zero(9, 7, 3, p);
        std::copy(img.samples(), img.samples() + img.sample_count() * 3, zero.samples());
        RenderOptions opt;
        opt.scale = 2.5;
        EXPECT_EQ(render(img, opt), render(zero, opt));
    }
}

// With random codes of every p: evaluation interpolates the samples, agrees between
// threads, and evaluation and display stay finite.
TEST(Evaluate, RandomCodesOfEveryPointBitCountEvaluateAndRender) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Image img = random_image(12, 10, 2, 30 + unsigned(p), true, p);
        ASSERT_TRUE(img.has_boundaries());
        for (int y = 0; y < 10; ++y)
            for (int x = 0; x < 12; ++x) {
                float v[2];
                evaluate(img, x, y, v);
                EXPECT_NEAR(v[0], img.sample(x, y)[0], 1e-6);
                EXPECT_NEAR(v[1], img.sample(x, y)[1], 1e-6);
            }
        std::mt19937 rng(40 + unsigned(p));
        std::uniform_real_distribution<double> u(-0.5, 11.5);
        std::vector<double> points(2 * 20000);
        for (auto& q : points) q = u(rng);
        const std::vector<float> one = evaluate(img, points, 1);
        EXPECT_EQ(one, evaluate(img, points, 3));
        EXPECT_TRUE(all_finite(one));
        for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper}) {
            RenderOptions opt;
            opt.scale = 3.7;
            opt.model = model;
            const std::vector<float> shown = render(img, opt);
            int w, h;
            render_size(img, opt.scale, w, h);
            EXPECT_EQ(shown.size(), std::size_t(w) * h * 2);
            EXPECT_TRUE(all_finite(shown)) << model_name(model);
        }
    }
}

// The point grids of different p share no point ((k + 0.5) / 2^p): the paper's point i
// re-expressed with p = 6 as 8 i + 4 sits 1/128 further right and down. The decoder reads
// that: the tile geometry moves by exactly that much, and the display moves a little.
TEST(Evaluate, ThePointBitCountIsReadNotAssumed) {
    const int w = 10, h = 8;
    const Image img3 = random_image(w, h, 1, 50, true, 3);
    Image img6(w, h, 1, 6);
    std::copy(img3.samples(), img3.samples() + img3.sample_count(), img6.samples());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Code c = img3.code(x, y);
            img6.set_code(x, y, Code::make(c.v_intact(), c.h_intact(), 8 * c.i() + 4, 8 * c.j() + 4, 6));
        }
    int tiles = 0;
    for (int ty = 0; ty + 1 < h; ++ty)
        for (int tx = 0; tx + 1 < w; ++tx) {
            const TileGeometry g3 = tile_geometry(img3, tx, ty), g6 = tile_geometry(img6, tx, ty);
            EXPECT_EQ(g3.cut_sides, g6.cut_sides);
            if (!g3.cut_sides) continue;
            ++tiles;
            EXPECT_DOUBLE_EQ(g6.bpx, g3.bpx + 1.0 / 128) << tx << ", " << ty;
            EXPECT_DOUBLE_EQ(g6.bpy, g3.bpy + 1.0 / 128) << tx << ", " << ty;
        }
    EXPECT_GT(tiles, 20);
    RenderOptions opt;
    opt.scale = 4;
    const std::vector<float> a = render(img3, opt), b = render(img6, opt);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_NE(a, b);
    double sum = 0;
    for (std::size_t k = 0; k < a.size(); ++k) sum += std::abs(double(a[k]) - b[k]);
    EXPECT_LT(sum / double(a.size()), 0.01);
}
