// refine_boundaries and refine in C++: boundaries given off by 0.3 sample come back to the
// area-sampled truth, the misfit never rises, and the image form makes the refined codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "area_sampled.hpp"
#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/make.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/refine.hpp"

using namespace bixels;
using bixels::test_scenes::area_sampled;

namespace {

Polyline circle(double cx, double cy, double r, int n = 96) {
    Polyline line;
    for (int k = 0; k <= n; ++k) {
        const double t = 2 * M_PI * (k % n) / n;
        line.push_back(Point{cx + r * std::cos(t), cy + r * std::sin(t)});
    }
    return line;
}

// The largest distance of the polylines' points from the circle.
double worst_on_circle(const std::vector<Polyline>& lines, double cx, double cy, double r) {
    double worst = 0;
    for (const Polyline& line : lines)
        for (const Point& p : line) worst = std::max(worst, std::abs(std::hypot(p.x - cx, p.y - cy) - r));
    return worst;
}

}  // namespace

TEST(Refine, StraightEdgesShiftedBy0_3ComeBack) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), offset(-0.5, 0.5);
    for (int k = 0; k < 4; ++k) {
        const double a = angle(rng), d = offset(rng);
        const double nx = std::cos(a), ny = std::sin(a);
        const std::vector<float> px = area_sampled(40, 40, [&](double x, double y) { return (x - 20) * nx + (y - 20) * ny < d; });
        // The true line, 0.3 off along its normal.
        const double s = d + 0.3;
        const Polyline given{Point{20 + s * nx - 40 * ny, 20 + s * ny + 40 * nx}, Point{20 + s * nx + 40 * ny, 20 + s * ny - 40 * nx}};
        RefineReport report;
        const std::vector<Polyline> refined = refine_boundaries({given}, px.data(), 40, 40, 3, {}, &report);
        double worst = 0;
        for (const Polyline& line : refined)
            for (const Point& p : line)
                if (p.x > 3 && p.x < 36 && p.y > 3 && p.y < 36)
                    worst = std::max(worst, std::abs((p.x - 20) * nx + (p.y - 20) * ny - d));
        EXPECT_LT(worst, 0.05) << "angle " << a << ", offset " << d;
        EXPECT_LT(report.error_after, report.error_before);
        EXPECT_GT(report.moved, 0);
    }
}

TEST(Refine, AGrownCircleShrinksBackAndStaysClosed) {
    const std::vector<float> px = area_sampled(32, 32, [](double x, double y) { return std::hypot(x - 15.3, y - 16.8) < 7.4; });
    const std::vector<Polyline> refined = refine_boundaries({circle(15.3, 16.8, 7.7)}, px.data(), 32, 32, 3);
    ASSERT_EQ(refined.size(), 1u);
    EXPECT_EQ(refined[0].front(), refined[0].back());
    EXPECT_LT(worst_on_circle(refined, 15.3, 16.8, 7.4), 0.08);
}

TEST(Refine, TheImageFormMakesTheRefinedCodes) {
    const std::vector<float> px = area_sampled(32, 32, [](double x, double y) { return std::hypot(x - 15.3, y - 16.8) < 7.4; });
    RasterizeOptions raster;
    raster.point_bits = 6;
    const Image pixels(32, 32, 3, px, std::vector<std::uint8_t>{});
    Image given(32, 32, 3, px, rasterize({circle(15.6, 16.6, 7.4)}, 32, 32, raster).codes);
    given = make(given);
    RefineReport report;
    const Image out = refine(given, pixels, {}, {}, &report);
    ASSERT_TRUE(report.make.has_value());
    EXPECT_EQ(out.point_bits(), 6);
    const std::vector<Polyline> expected = refine_boundaries(boundary_polylines(given), px.data(), 32, 32, 3);
    EXPECT_EQ(out.codes(), rasterize(expected, 32, 32, raster).codes);
    EXPECT_LT(worst_on_circle(boundary_polylines(out), 15.3, 16.8, 7.4), worst_on_circle(boundary_polylines(given), 15.3, 16.8, 7.4));
}

TEST(Refine, BadInputThrowsNamingTheProblem) {
    const std::vector<float> px(16 * 16 * 3, 0.5f);
    RefineOptions opt;
    opt.max_shift = -1;
    EXPECT_THROW(refine_boundaries({}, px.data(), 16, 16, 3, opt), Error);
    EXPECT_THROW(refine_boundaries({}, px.data(), 0, 16, 3), Error);
    std::vector<float> bad = px;
    bad[7] = NAN;
    try {
        refine_boundaries({}, bad.data(), 16, 16, 3);
        FAIL() << "non-finite pixels accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("column 2, row 0, channel 1"), std::string::npos) << e.what();
    }
    const Image small(8, 8, 3, std::vector<float>(8 * 8 * 3, 0.5f), std::vector<std::uint8_t>{});
    EXPECT_THROW(refine(Image(16, 16, 3, px, std::vector<std::uint8_t>{}), small), Error);
}
