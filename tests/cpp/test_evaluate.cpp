#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bixels/evaluate.hpp"

using namespace bixels;

namespace {

Image random_image(int w, int h, int c, unsigned seed, bool boundaries) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-1, 1);
    std::uniform_int_distribution<int> byte(0, 255);
    Image img(w, h, c);
    for (std::size_t k = 0; k < img.sample_count() * std::size_t(c); ++k) img.samples()[k] = value(rng);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            img.set_code(x, y, Code(std::uint8_t(boundaries ? byte(rng) : 0xC0 | (byte(rng) & 63))));
    return img;
}

}  // namespace

TEST(Evaluate, BoundaryFreeEqualsBilinear) {
    const Image img = random_image(9, 7, 3, 1, false);
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1, 9);
    for (int k = 0; k < 1000; ++k) {
        const double x = u(rng), y = u(rng) * 0.75;
        float a[3], b[3];
        evaluate(img, x, y, a);
        evaluate_bilinear(img, x, y, b);
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], b[c]);
    }
}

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
