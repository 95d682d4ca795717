#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/labels.hpp"
#include "boundary_oracle.hpp"
#include "error_of.hpp"

using namespace bixels;

namespace {

// Edges whose two samples differ by `differ(a, b)` on a w x h map of sample values.
template <class T, class Differ>
oracle::Cuts cuts_between(const std::vector<T>& map, int w, int h, Differ differ) {
    oracle::Cuts c(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const T s = map[std::size_t(y) * w + x];
            if (y + 1 < h && differ(s, map[std::size_t(y + 1) * w + x])) c.v[std::size_t(y) * w + x] = 1;
            if (x + 1 < w && differ(s, map[std::size_t(y) * w + x + 1])) c.hz[std::size_t(y) * w + x] = 1;
        }
    return c;
}

void expect_cuts(const Rasterized& r, const oracle::Cuts& expected, const std::string& what) {
    const oracle::Cuts got = oracle::cuts_of(r.codes);
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            EXPECT_EQ(got.v_cut(x, y), expected.v_cut(x, y)) << what << ": V edge below sample (" << x << ", " << y << ")";
            EXPECT_EQ(got.h_cut(x, y), expected.h_cut(x, y)) << what << ": H edge right of sample (" << x << ", " << y << ")";
        }
    EXPECT_EQ(r.report.cut_edges, expected.count()) << what;
}

// A map of labels at `factor` times the samples' resolution: each sample's label repeated
// over its factor x factor block.
std::vector<std::int64_t> upsample(const std::vector<std::int64_t>& labels, int w, int h, int factor) {
    std::vector<std::int64_t> out(std::size_t(w) * factor * h * factor);
    for (int j = 0; j < h * factor; ++j)
        for (int i = 0; i < w * factor; ++i)
            out[std::size_t(j) * w * factor + i] = labels[std::size_t(j / factor) * w + i / factor];
    return out;
}

}  // namespace

// Marching squares crosses every pair of 4-neighbours with different labels midway, and
// nothing else: the codes cut exactly the edges between different labels, however many
// labels meet where.
TEST(Labels, CodesCutExactlyBetweenDifferentLabels) {
    const int w = 13, h = 11;
    std::mt19937 rng(5);
    for (int labels : {2, 3, 5}) {
        std::uniform_int_distribution<int> pick(0, labels - 1);
        std::vector<std::int64_t> map(std::size_t(w) * h);
        for (auto& l : map) l = 1000 * pick(rng) - 7;  // any int64 values, negative too
        const Rasterized r = codes_from_labels(map.data(), w, h, 1);
        ASSERT_EQ(r.width, w);
        ASSERT_EQ(r.height, h);
        const oracle::Cuts expected = cuts_between(map, w, h, [](auto a, auto b) { return a != b; });
        expect_cuts(r, expected, std::to_string(labels) + " labels");
        // So the regions of the codes are the label map's 4-connected regions.
        EXPECT_EQ(oracle::components(oracle::cuts_of(r.codes)), oracle::components(expected));
        EXPECT_EQ(oracle::Codes(r.codes), oracle::canonical(r.codes));
    }
}

TEST(Labels, StraightBoundaryRunsMidwayBetweenTheLabels) {
    const int w = 10, h = 8;
    std::vector<std::int64_t> map(std::size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) map[std::size_t(y) * w + x] = x <= 4 ? 1 : 2;
    const std::vector<Polyline> lines = label_contours(map.data(), w, h, 1);
    ASSERT_EQ(lines.size(), 1u);
    for (const Point& p : lines[0]) EXPECT_EQ(p.x, 4.5);
    // It runs on to the image's outer edge, half a sample beyond the samples.
    const double top = std::min(lines[0].front().y, lines[0].back().y);
    const double bottom = std::max(lines[0].front().y, lines[0].back().y);
    EXPECT_EQ(top, -0.5);
    EXPECT_EQ(bottom, h - 0.5);

    const Rasterized r = codes_from_labels(map.data(), w, h, 1);
    const oracle::Cuts c = oracle::cuts_of(r.codes);
    for (int ty = 0; ty + 1 < h; ++ty) {
        EXPECT_EQ(oracle::tile_cut_count(c, 4, ty), 2);
        EXPECT_LE(std::abs(oracle::boundary_point(r.codes, 4, ty).x - 4.5), 1.0 / 16);
    }
    EXPECT_EQ(r.report.tiles_used, h - 1);
}

// A finer map whose blocks repeat a sample map's labels has its boundaries at the same
// places (block edges map to the sample grid's half-way lines), so it cuts the same edges.
TEST(Labels, FinerMapOfBlocksCutsLikeTheSampleMap) {
    const int w = 10, h = 8;
    std::vector<std::int64_t> labels(std::size_t(w) * h, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x >= 7) labels[std::size_t(y) * w + x] = 2;
            else if (x >= 3 && y >= 2 && y <= 5) labels[std::size_t(y) * w + x] = 1;
        }
    const oracle::Cuts expected = cuts_between(labels, w, h, [](auto a, auto b) { return a != b; });
    for (int factor : {1, 2, 3, 4}) {
        const std::vector<std::int64_t> map = upsample(labels, w, h, factor);
        const Rasterized r = codes_from_labels(map.data(), w * factor, h * factor, factor);
        ASSERT_EQ(r.width, w);
        ASSERT_EQ(r.height, h);
        expect_cuts(r, expected, "factor " + std::to_string(factor));
        EXPECT_EQ(r.report.junctions, 2) << "factor " << factor;  // where labels 0, 1 and 2 meet
        // Away from the corners the left side is the straight line x = 2.5.
        EXPECT_LE(std::abs(oracle::boundary_point(r.codes, 2, 3).x - 2.5), 1.0 / 16) << "factor " << factor;
    }
}

// A mask cuts the edges whose samples lie on different sides of the level (inside: >= level).
TEST(Labels, MaskCodesCutExactlyWhereTheMaskCrossesItsLevel) {
    const int w = 12, h = 9;
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> quarter(0, 4);
    std::uniform_real_distribution<double> any(-1, 2);
    for (int round = 0; round < 2; ++round) {
        std::vector<double> alpha(std::size_t(w) * h);
        // First on quarters, so that many values equal the level exactly; then anything.
        for (double& a : alpha) a = round == 0 ? quarter(rng) / 4.0 : any(rng);
        const double level = 0.5;
        const Rasterized r = codes_from_mask(alpha.data(), w, h, 1, level);
        const oracle::Cuts expected =
            cuts_between(alpha, w, h, [&](double a, double b) { return (a >= level) != (b >= level); });
        expect_cuts(r, expected, "round " + std::to_string(round));
    }
}

// The mask's contour is linearly interpolated between pixels: on a ramp whose value is the
// sample x coordinate of each map pixel, the level-L contour is the line x = L at any factor.
TEST(Labels, MaskContourOfARampIsTheLevelLine) {
    const int w = 9, h = 6;
    const double level = 3.3;
    for (int factor : {1, 2, 4}) {
        const int mw = w * factor, mh = h * factor;
        std::vector<double> alpha(std::size_t(mw) * mh);
        for (int j = 0; j < mh; ++j)
            for (int i = 0; i < mw; ++i) alpha[std::size_t(j) * mw + i] = (i + 0.5) / factor - 0.5;
        const std::vector<Polyline> lines = mask_contours(alpha.data(), mw, mh, factor, level);
        ASSERT_EQ(lines.size(), 1u) << "factor " << factor;
        for (const Point& p : lines[0]) EXPECT_NEAR(p.x, level, 1e-9) << "factor " << factor;
        const Rasterized r = codes_from_mask(alpha.data(), mw, mh, factor, level);
        oracle::Cuts expected(w, h);
        for (int y = 0; y < h; ++y) expected.hz[std::size_t(y) * w + 3] = 1;
        expect_cuts(r, expected, "factor " + std::to_string(factor));
        for (int ty = 0; ty + 1 < h; ++ty)
            EXPECT_LE(std::abs(oracle::boundary_point(r.codes, 3, ty).x - level), 1.0 / 16) << "factor " << factor;
    }
}

TEST(Labels, BadMapsAreRefusedNamingTheProblem) {
    const std::vector<std::int64_t> labels(7 * 6, 0);
    const std::vector<double> alpha(8 * 6, 0.0);
    std::string m = error_of([&] { codes_from_labels(labels.data(), 7, 6, 2); });
    EXPECT_NE(m.find("7 x 6"), std::string::npos) << m;
    EXPECT_NE(m.find("factor 2"), std::string::npos) << m;
    m = error_of([&] { codes_from_labels(labels.data(), 7, 6, 0); });
    EXPECT_NE(m.find("factor"), std::string::npos) << m;
    m = error_of([&] { codes_from_labels(labels.data(), 7, 1, 1); });
    EXPECT_NE(m.find("2 x 2"), std::string::npos) << m;
    m = error_of([&] { codes_from_mask(alpha.data(), 8, 4, 4, 0.5); });
    EXPECT_NE(m.find("2 x 2"), std::string::npos) << m;
    std::vector<double> bad = alpha;
    bad[2 * 8 + 5] = std::nan("");
    m = error_of([&] { codes_from_mask(bad.data(), 8, 6, 1, 0.5); });
    EXPECT_NE(m.find("row 2, column 5"), std::string::npos) << m;
    m = error_of([&] { codes_from_mask(alpha.data(), 8, 6, 1, std::nan("")); });
    EXPECT_NE(m.find("level"), std::string::npos) << m;
}

// Random block maps at factor 2 and 3: smoothing the staircase of the finer map's contours
// never moves a boundary across a sample, so every sample stays with its block's label.
TEST(Labels, RandomBlockMapsCutLikeTheirSampleMaps) {
    const int w = 9, h = 8;
    std::mt19937 rng(23);
    std::uniform_int_distribution<int> pick(0, 2);
    for (int round = 0; round < 4; ++round) {
        std::vector<std::int64_t> labels(std::size_t(w) * h);
        for (auto& l : labels) l = pick(rng);
        const oracle::Cuts expected = cuts_between(labels, w, h, [](auto a, auto b) { return a != b; });
        for (int factor : {2, 3}) {
            const std::vector<std::int64_t> map = upsample(labels, w, h, factor);
            const Rasterized r = codes_from_labels(map.data(), w * factor, h * factor, factor);
            expect_cuts(r, expected, "round " + std::to_string(round) + ", factor " + std::to_string(factor));
        }
    }
}

// Spec section 2a: the contours go through the rasteriser's options, point bits included; on
// every grid a straight contour's points lie within half a grid step of it.
TEST(Labels, PointBitsOptionPlacesPointsOnTheFinerGrid) {
    const int w = 10, h = 8;
    std::vector<std::int64_t> labels(std::size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) labels[std::size_t(y) * w + x] = x <= 4 ? 1 : 2;
    const int mw = 9 * 2, mh = 6 * 2;
    const double level = 3.3;
    std::vector<double> alpha(std::size_t(mw) * mh);
    for (int j = 0; j < mh; ++j)
        for (int i = 0; i < mw; ++i) alpha[std::size_t(j) * mw + i] = (i + 0.5) / 2 - 0.5;
    for (int p = bixels::Code::kMinPointBits; p <= bixels::Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        RasterizeOptions opt;
        opt.point_bits = p;
        const double half_step = 0.5 / (1 << p);
        const Rasterized r = codes_from_labels(labels.data(), w, h, 1, opt);
        EXPECT_EQ(r.codes.point_bits(), p);
        const oracle::Cuts expected = cuts_between(labels, w, h, [](auto a, auto b) { return a != b; });
        expect_cuts(r, expected, "labels");
        EXPECT_EQ(oracle::Codes(r.codes), oracle::canonical(r.codes));
        for (int ty = 0; ty + 1 < h; ++ty)
            EXPECT_LE(std::abs(oracle::boundary_point(r.codes, 4, ty).x - 4.5), half_step) << "tile row " << ty;

        const Rasterized m = codes_from_mask(alpha.data(), mw, mh, 2, level, opt);
        EXPECT_EQ(m.codes.point_bits(), p);
        for (int ty = 0; ty + 1 < 6; ++ty)
            EXPECT_LE(std::abs(oracle::boundary_point(m.codes, 3, ty).x - level), half_step) << "tile row " << ty;
    }
}
