// detect_boundaries in C++: straight edges and a disc, rendered by area sampling, found
// within a few hundredths of a pixel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bixels/detect.hpp"
#include "bixels/error.hpp"

using namespace bixels;

namespace {

// Pixels covered by {inside(x, y)}, area-sampled on 32 x 32 points a pixel, two colours.
template <class Inside>
std::vector<float> area_sampled(int w, int h, Inside inside) {
    std::vector<float> px(std::size_t(w) * h * 3);
    const int n = 32;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int count = 0;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) count += inside(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n);
            const double a = double(count) / (n * n);
            const float colour[3] = {float(0.2 + 0.7 * a), float(0.3 + 0.5 * a), float(0.6 - 0.3 * a)};
            for (int c = 0; c < 3; ++c) px[(std::size_t(y) * w + x) * 3 + c] = std::round(colour[c] * 255) / 255;
        }
    return px;
}

}  // namespace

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
