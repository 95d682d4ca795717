// detect_boundaries in C++: straight edges and a disc, rendered by area sampling, found
// within a few hundredths of a pixel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "area_sampled.hpp"
#include "bixels/detect.hpp"
#include "bixels/error.hpp"

using namespace bixels;
using bixels::test_scenes::area_sampled;

TEST(Detect, StraightEdgesLieOnTheTrueLine) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), offset(-0.5, 0.5);
    for (int k = 0; k < 6; ++k) {
        const double a = angle(rng), d = offset(rng);
        const double nx = std::cos(a), ny = std::sin(a);
        const auto inside = [&](double x, double y) { return (x - 20) * nx + (y - 20) * ny < d; };
        const std::vector<float> px = area_sampled(40, 40, inside);
        const Detected found = detect_boundaries(px.data(), 40, 40, 3);
        ASSERT_FALSE(found.polylines.empty());
        double worst = 0;
        for (const Polyline& line : found.polylines)
            for (const Point& p : line)
                if (p.x > 3 && p.x < 36 && p.y > 3 && p.y < 36)
                    worst = std::max(worst, std::abs((p.x - 20) * nx + (p.y - 20) * ny - d));
        EXPECT_LT(worst, 0.03) << "angle " << a << ", offset " << d;
    }
}

TEST(Detect, ADiscIsOneClosedLoopOnTheCircle) {
    const auto inside = [](double x, double y) { return std::hypot(x - 15.3, y - 16.8) < 7.4; };
    const std::vector<float> px = area_sampled(32, 32, inside);
    const Detected found = detect_boundaries(px.data(), 32, 32, 3);
    ASSERT_EQ(found.polylines.size(), 1u);
    EXPECT_EQ(found.polylines[0].front(), found.polylines[0].back());
    for (const Point& p : found.polylines[0]) EXPECT_LT(std::abs(std::hypot(p.x - 15.3, p.y - 16.8) - 7.4), 0.05);
    EXPECT_EQ(found.report.junctions, 0);
}

TEST(Detect, RefusesOptionsOutOfRange) {
    const float px[4] = {0, 0, 0, 0};
    DetectOptions bad;
    bad.contrast = -1;
    EXPECT_THROW(detect_boundaries(px, 2, 2, 1, bad), Error);
    EXPECT_THROW(detect_boundaries(px, 0, 2, 1), Error);
}
