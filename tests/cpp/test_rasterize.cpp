#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/image.hpp"
#include "bixels/rasterize.hpp"
#include "boundary_oracle.hpp"
#include "error_of.hpp"
#include "random_bixels.hpp"

using namespace bixels;

namespace {

// The report's counts, recounted from the codes; and the codes in the writers' form.
void expect_report_matches_codes(const Rasterized& r) {
    const oracle::Cuts c = oracle::cuts_of(r.codes);
    long long used = 0, junctions = 0;
    for (int ty = 0; ty + 1 < r.height; ++ty)
        for (int tx = 0; tx + 1 < r.width; ++tx) {
            const int n = oracle::tile_cut_count(c, tx, ty);
            used += n > 0;
            junctions += n >= 3;
        }
    EXPECT_EQ(r.report.tiles_used, used);
    EXPECT_EQ(r.report.junctions, junctions);
    EXPECT_EQ(r.report.cut_edges, c.count());
    EXPECT_EQ(oracle::Codes(r.codes), oracle::canonical(r.codes));
}

void expect_cuts(const Rasterized& r, const oracle::Cuts& expected) {
    const oracle::Cuts got = oracle::cuts_of(r.codes);
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            EXPECT_EQ(got.v_cut(x, y), expected.v_cut(x, y)) << "V edge below sample (" << x << ", " << y << ")";
            EXPECT_EQ(got.h_cut(x, y), expected.h_cut(x, y)) << "H edge right of sample (" << x << ", " << y << ")";
        }
}

// The grid point (spec sections 2 and 2a: (k + 0.5) / 2^p) nearest a tile-local coordinate,
// by default on the grid rasterize uses by default.
double nearest_grid(double local, int p = RasterizeOptions{}.point_bits) {
    const double n = std::ldexp(1.0, p);
    const double k = std::clamp(std::round(local * n - 0.5), 0.0, n - 1);
    return (k + 0.5) / n;
}

Polyline loop(std::vector<Point> pts) {
    pts.push_back(pts.front());
    return pts;
}

}  // namespace

TEST(Rasterize, StraightSegmentCutsTheEdgesItCrossesAndKeepsItsPointsOnIt) {
    const int w = 10, h = 8;
    const Point a{0.3, 1.37}, b{8.6, 5.81};
    const Rasterized r = rasterize({{a, b}}, w, h);
    const oracle::Cuts expected = oracle::separated({{a, b}}, w, h);
    expect_cuts(r, expected);
    expect_report_matches_codes(r);
    EXPECT_GT(expected.count(), 8);
    EXPECT_EQ(r.report.junctions, 0);
    EXPECT_EQ(r.report.merged_pieces, 0);
    EXPECT_EQ(r.report.uncut_polylines, 0);

    // The tiles holding points are the tiles the segment passes through, each of them on
    // the segment to within half a grid step.
    const oracle::Cuts got = oracle::cuts_of(r.codes);
    for (int ty = 0; ty + 1 < h; ++ty)
        for (int tx = 0; tx + 1 < w; ++tx) {
            Point p, q;
            const bool crosses = oracle::clip(a, b, tx, ty, tx + 1, ty + 1, p, q) &&
                                 std::hypot(q.x - p.x, q.y - p.y) > 1e-9;
            EXPECT_EQ(oracle::tile_cut_count(got, tx, ty) > 0, crosses) << "tile " << tx << ", " << ty;
            if (crosses)
                EXPECT_LE(oracle::distance_to_segment(oracle::boundary_point(r.codes, tx, ty), a, b), 1.0 / 16 + 1e-12)
                    << "tile " << tx << ", " << ty;
        }
    // The ends are kept: each end tile's point is the grid point nearest the end.
    const Point pa = oracle::boundary_point(r.codes, 0, 1), pb = oracle::boundary_point(r.codes, 8, 5);
    EXPECT_DOUBLE_EQ(pa.x, 0 + nearest_grid(0.3));
    EXPECT_DOUBLE_EQ(pa.y, 1 + nearest_grid(0.37));
    EXPECT_DOUBLE_EQ(pb.x, 8 + nearest_grid(0.6));
    EXPECT_DOUBLE_EQ(pb.y, 5 + nearest_grid(0.81));

    // The reported distance, measured here on the stored segments by brute force.
    const double d = oracle::hausdorff(oracle::stored_segments(r.codes), {{a, b}}, 1.0 / 256);
    EXPECT_NEAR(r.report.max_distance, d, 0.02);
    EXPECT_LE(r.report.max_distance, 0.1);
}

TEST(Rasterize, ClosedPolygonSeparatesTheSamplesInsideFromThoseOutside) {
    const int w = 12, h = 11;
    const std::vector<Point> corners = {{2.3, 2.2}, {9.7, 2.4}, {9.6, 8.3}, {2.1, 7.8}};
    const Polyline square = loop(corners);
    const Rasterized r = rasterize({square}, w, h);
    expect_cuts(r, oracle::separated({square}, w, h));
    expect_report_matches_codes(r);
    EXPECT_EQ(r.report.junctions, 0);
    EXPECT_EQ(r.report.dropped_loops, 0);

    // Two regions: the samples inside, and those outside.
    const std::vector<int> id = oracle::components(oracle::cuts_of(r.codes));
    EXPECT_EQ(oracle::component_count(id), 2u);
    int in_id = -1, out_id = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool in = oracle::inside(square, {double(x), double(y)});
            int& want = in ? in_id : out_id;
            if (want < 0) want = id[std::size_t(y) * w + x];
            EXPECT_EQ(id[std::size_t(y) * w + x], want) << x << ", " << y;
        }
    EXPECT_NE(in_id, out_id);

    // The stored boundary is one closed chain: every point on two cut sides.
    Image img(w, h, 1, std::vector<float>(std::size_t(w) * h), r.codes);
    const PointGraph g = boundary_graph(img);
    std::vector<int> degree(g.nodes.size(), 0);
    for (const auto& e : g.edges) ++degree[std::size_t(e.first)], ++degree[std::size_t(e.second)];
    for (int d : degree) EXPECT_EQ(d, 2);
    EXPECT_EQ((long long)g.edges.size(), r.report.cut_edges);
    const std::vector<Polyline> lines = boundary_polylines(img);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_TRUE(is_closed(lines[0]));

    // Each corner stays a boundary point: its tile holds the grid point nearest it.
    for (const Point& c : corners) {
        const int tx = int(c.x), ty = int(c.y);
        const Point p = oracle::boundary_point(r.codes, tx, ty);
        EXPECT_DOUBLE_EQ(p.x, tx + nearest_grid(c.x - tx));
        EXPECT_DOUBLE_EQ(p.y, ty + nearest_grid(c.y - ty));
    }
    EXPECT_LE(r.report.max_distance, 0.15);
    EXPECT_NEAR(r.report.max_distance,
                oracle::hausdorff(oracle::stored_segments(r.codes), oracle::clipped_segments({square}, w, h),
                                  1.0 / 128),
                0.02);
}

TEST(Rasterize, BoundariesOutsideTheImageCutNothing) {
    const int w = 7, h = 6;
    const Polyline above = {{-5, -3}, {20, -1}};
    const Polyline past_corner = {{-2, 1.8}, {1.8, -2}};  // x + y = -0.2: outside, near sample (0, 0)
    const Polyline around_all = loop({{-1, -1}, {8, -1}, {8, 7}, {-1, 7}});  // encloses every sample
    const Rasterized r = rasterize({above, past_corner, around_all}, w, h);
    EXPECT_EQ(oracle::Codes(r.codes), oracle::Codes(CodeGrid(w, h, RasterizeOptions{}.point_bits)));
    EXPECT_EQ(r.report.cut_edges, 0);
    EXPECT_EQ(r.report.tiles_used, 0);
    EXPECT_EQ(r.report.uncut_polylines, 2);
    EXPECT_EQ(r.report.dropped_loops, 1);
    EXPECT_EQ(r.report.max_distance, 0.0);
}

TEST(Rasterize, LineLeavingTheImageRunsToItsOuterEdge) {
    const int w = 9, h = 7;
    const Polyline line = {{-3.0, 2.3}, {4.2, 3.6}, {12.5, 5.2}};
    const Rasterized r = rasterize({line}, w, h);
    expect_cuts(r, oracle::separated({line}, w, h));
    expect_report_matches_codes(r);
    const Image img(w, h, 1, std::vector<float>(std::size_t(w) * h), r.codes);
    const std::vector<Polyline> stored = boundary_polylines(img);
    ASSERT_EQ(stored.size(), 1u);
    // Its exits: perpendicular to the left and right sides, half a sample beyond the samples.
    const Point first = stored[0].front(), last = stored[0].back();
    const Point left = first.x < last.x ? first : last, right = first.x < last.x ? last : first;
    EXPECT_EQ(left.x, -0.5);
    EXPECT_EQ(right.x, w - 0.5);
    EXPECT_EQ(left.y, oracle::boundary_point(r.codes, 0, 2).y);
    EXPECT_EQ(right.y, oracle::boundary_point(r.codes, w - 2, 4).y);
}

// A boundary exactly on a sample row or column counts as lying infinitesimally below or
// right of it (rasterize.hpp): the same codes as the line moved by far less than a grid step.
TEST(Rasterize, BoundaryOnASampleLineCountsAsJustBelowOrRightOfIt) {
    const int w = 8, h = 7;
    const double eps = 1e-9;
    const Polyline on_row = {{-1, 3}, {9, 3}}, below_row = {{-1, 3 + eps}, {9, 3 + eps}};
    const Polyline on_col = {{2, -1}, {2, 8}}, right_of_col = {{2 + eps, -1}, {2 + eps, 8}};
    const Rasterized row = rasterize({on_row}, w, h), col = rasterize({on_col}, w, h);
    EXPECT_EQ(row.codes, rasterize({below_row}, w, h).codes);
    EXPECT_EQ(col.codes, rasterize({right_of_col}, w, h).codes);
    // The moved lines' cuts, found by intersection: the V edges from row 3 to row 4, the H
    // edges from column 2 to column 3.
    expect_cuts(row, oracle::separated({below_row}, w, h));
    expect_cuts(col, oracle::separated({right_of_col}, w, h));
    EXPECT_EQ(row.report.cut_edges, w);
    EXPECT_EQ(col.report.cut_edges, h);
}

TEST(Rasterize, RepeatedCrossingsOfAnEdgeMergeAndLoopsCutOnlyWhatTheySeparate) {
    const int w = 7, h = 6;
    // Open: down across the edge (1, 1)-(2, 1) and back up across it.
    const Polyline zigzag = {{1.5, 0.4}, {1.5, 1.6}, {1.6, 0.4}};
    const Rasterized open = rasterize({zigzag}, w, h);
    expect_cuts(open, oracle::separated({zigzag}, w, h));
    expect_report_matches_codes(open);
    EXPECT_EQ(open.report.cut_edges, 1);
    EXPECT_EQ(open.report.merged_pieces, 1);

    // Closed: around sample (3, 3), with a bulge over the edge (4, 2)-(4, 3) and back.
    const Polyline bulging = loop({{2.6, 2.6}, {3.4, 2.6}, {4.3, 2.7}, {4.3, 2.8}, {3.4, 2.9}, {3.4, 3.4}, {2.6, 3.4}});
    const Rasterized closed = rasterize({bulging}, w, h);
    const oracle::Cuts expected = oracle::separated({bulging}, w, h);
    EXPECT_FALSE(expected.v_cut(4, 2));
    expect_cuts(closed, expected);
    expect_report_matches_codes(closed);
    EXPECT_EQ(closed.report.cut_edges, 4);  // the four edges of sample (3, 3)
    EXPECT_EQ(closed.report.merged_pieces, 2);

    // A loop enclosing no sample cuts nothing and is dropped.
    const Polyline tiny = loop({{3.2, 3.2}, {3.8, 3.2}, {3.8, 3.8}, {3.2, 3.8}});
    const Rasterized none = rasterize({tiny}, w, h);
    EXPECT_EQ(none.report.cut_edges, 0);
    EXPECT_EQ(none.report.dropped_loops, 1);
}

TEST(Rasterize, CrossingLinesMeetAtAJunctionAtTheirIntersection) {
    const int w = 12, h = 10;
    const Polyline a = {{0.2, 4.3}, {11.7, 5.1}}, b = {{6.7, 0.2}, {6.1, 9.7}};
    const Rasterized r = rasterize({a, b}, w, h);
    expect_cuts(r, oracle::separated({a, b}, w, h));
    expect_report_matches_codes(r);
    EXPECT_EQ(r.report.junctions, 1);
    // The intersection, and the tile holding it: the junction, its point the nearest grid point.
    const double dx = a[1].x - a[0].x, dy = a[1].y - a[0].y, ex = b[1].x - b[0].x, ey = b[1].y - b[0].y;
    const double t = ((b[0].x - a[0].x) * ey - (b[0].y - a[0].y) * ex) / (dx * ey - dy * ex);
    const Point x{a[0].x + t * dx, a[0].y + t * dy};
    const int tx = int(x.x), ty = int(x.y);
    EXPECT_EQ(oracle::tile_cut_count(oracle::cuts_of(r.codes), tx, ty), 4);
    const Point p = oracle::boundary_point(r.codes, tx, ty);
    EXPECT_DOUBLE_EQ(p.x, tx + nearest_grid(x.x - tx));
    EXPECT_DOUBLE_EQ(p.y, ty + nearest_grid(x.y - ty));
}

// The boundary graph of any codes, rasterised again, gives the codes back: its segments
// cross exactly their cut sides and pass through grid points (boundary_graph.hpp,
// rasterize.hpp).
TEST(Rasterize, BoundaryPolylinesOfAnyCodesRasteriseBackToThem) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
        Image img = random_bixels(9, 7, 1, seed);
        img.canonicalize_codes();
        const CodeGrid codes = img.codes();
        RasterizeOptions options;
        options.point_bits = img.point_bits();
        const Rasterized r = rasterize(boundary_polylines(img), img.width(), img.height(), options);
        EXPECT_EQ(oracle::Codes(r.codes), oracle::Codes(codes)) << "seed " << seed;
    }
}

TEST(Rasterize, OutputDoesNotDependOnThreads) {
    std::vector<Point> circle;
    for (int k = 0; k < 200; ++k) {
        const double t = 2 * std::acos(-1.0) * k / 200;
        circle.push_back({10.3 + 6.2 * std::cos(t), 9.6 + 5.1 * std::sin(t)});
    }
    const Polyline ring = loop(circle);
    RasterizeOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Rasterized a = rasterize({ring}, 21, 20, one), b = rasterize({ring}, 21, 20, two);
    EXPECT_EQ(a.codes, b.codes);
    EXPECT_EQ(a.report.tiles_used, b.report.tiles_used);
    EXPECT_EQ(a.report.max_distance, b.report.max_distance);
    expect_cuts(a, oracle::separated({ring}, 21, 20));
    expect_report_matches_codes(a);
    EXPECT_LE(a.report.max_distance, 0.15);
}

TEST(Rasterize, BadInputThrowsNamingTheProblem) {
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string nan = message([] {
        rasterize({{{0, 0}, {1, 1}}, {{0.5, 0.5}, {1.5, 2.5}, {std::nan(""), 1.0}}}, 4, 4);
    });
    EXPECT_NE(nan.find("polyline 1"), std::string::npos) << nan;
    EXPECT_NE(nan.find("point 2"), std::string::npos) << nan;
    EXPECT_NE(nan.find("finite"), std::string::npos) << nan;
    const std::string inf = message([] { rasterize({{{0, 0}, {HUGE_VAL, 1.0}}}, 4, 4); });
    EXPECT_NE(inf.find("finite"), std::string::npos) << inf;
    const std::string small = message([] { rasterize({}, 1, 5); });
    EXPECT_NE(small.find("2 x 2"), std::string::npos) << small;
    RasterizeOptions opt;
    opt.threads = -1;
    const std::string threads = message([&] { rasterize({}, 4, 4, opt); });
    EXPECT_NE(threads.find("threads"), std::string::npos) << threads;
}

// Random open polylines and (possibly self-crossing) loops, some reaching outside the
// image: the cuts are the oracle's, the counts the codes'.
TEST(Rasterize, RandomPolylinesCutWhatTheySeparate) {
    const int w = 11, h = 9;
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> px(-2.0, w + 1.0), py(-2.0, h + 1.0);
    std::uniform_int_distribution<int> count(2, 6);
    for (int round = 0; round < 30; ++round) {
        std::vector<Polyline> lines;
        for (int k = 0; k < 1 + round % 3; ++k) {
            Polyline line;
            const int n = count(rng);
            for (int i = 0; i < n; ++i) line.push_back({px(rng), py(rng)});
            if ((round + k) % 2 && n >= 3) line.push_back(line.front());
            lines.push_back(line);
        }
        const Rasterized r = rasterize(lines, w, h);
        SCOPED_TRACE("round " + std::to_string(round));
        expect_cuts(r, oracle::separated(lines, w, h));
        expect_report_matches_codes(r);
    }
}

namespace {

// Straight lines across a w x h image at random angles and offsets (seeded), each one
// segment reaching far outside the image.
std::vector<Polyline> random_lines(int w, int h, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(0, std::acos(-1.0)), cx(0.2 * w, 0.8 * (w - 1)),
        cy(0.2 * h, 0.8 * (h - 1));
    std::vector<Polyline> lines;
    for (int k = 0; k < count; ++k) {
        const double t = angle(rng), x = cx(rng), y = cy(rng), L = 3.0 * (w + h);
        lines.push_back({{x - L * std::cos(t), y - L * std::sin(t)}, {x + L * std::cos(t), y + L * std::sin(t)}});
    }
    return lines;
}

// A closed polygon of n vertices on the circle of radius r around c.
Polyline circle(Point c, double r, int n) {
    std::vector<Point> pts;
    for (int k = 0; k < n; ++k) {
        const double t = 2 * std::acos(-1.0) * (k + 0.25) / n;
        pts.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
    }
    return loop(pts);
}

// The oracle's distance between the input inside the tile grid and the stored boundary.
double stored_deviation(const std::vector<Polyline>& input, const Rasterized& r) {
    return oracle::hausdorff(oracle::stored_segments(r.codes), oracle::clipped_segments(input, r.width, r.height),
                             1.0 / 256);
}

RasterizeOptions with_point_bits(int p) {
    RasterizeOptions opt;
    opt.point_bits = p;
    return opt;
}

}  // namespace

// Spec section 2a: finer points follow a straight boundary closer. The oracle's distance
// between each line (inside the tile grid) and the stored segments: within 0.02 sample at
// p = 6, and the mean and largest over the set fall as p grows. The cuts do not depend on p.
TEST(Rasterize, FinerPointsFollowStraightLinesCloser) {
    const int w = 17, h = 13;
    std::vector<std::vector<Polyline>> inputs;
    for (const Polyline& line : random_lines(w, h, 30, 101)) inputs.push_back({line});
    // And segments ending inside the image, at least three samples long.
    std::mt19937 rng(102);
    std::uniform_real_distribution<double> px(0.05, w - 1.05), py(0.05, h - 1.05);
    while (inputs.size() < 50) {
        const Point a{px(rng), py(rng)}, b{px(rng), py(rng)};
        if (std::hypot(b.x - a.x, b.y - a.y) >= 3) inputs.push_back({{a, b}});
    }
    std::vector<double> mean(8, 0.0), worst(8, 0.0);
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        for (std::size_t k = 0; k < inputs.size(); ++k) {
            const Rasterized r = rasterize(inputs[k], w, h, with_point_bits(p));
            ASSERT_EQ(r.codes.point_bits(), p);
            expect_cuts(r, oracle::separated(inputs[k], w, h));
            expect_report_matches_codes(r);
            const double d = stored_deviation(inputs[k], r);
            if (p == 6) EXPECT_LE(d, 0.02) << "input " << k;
            mean[std::size_t(p)] += d / double(inputs.size());
            worst[std::size_t(p)] = std::max(worst[std::size_t(p)], d);
        }
    }
    const double tolerance = 0.002;
    for (int p = Code::kMinPointBits; p < Code::kMaxPointBits; ++p) {
        EXPECT_LE(mean[std::size_t(p + 1)], mean[std::size_t(p)] + tolerance) << "mean, p = " << p << " to " << p + 1;
        EXPECT_LE(worst[std::size_t(p + 1)], worst[std::size_t(p)] + tolerance) << "max, p = " << p << " to " << p + 1;
    }
    // Each two more bits at least halve it.
    EXPECT_LE(mean[5], mean[3] / 2);
    EXPECT_LE(mean[7], mean[5] / 2);
    EXPECT_LE(worst[5], worst[3] / 2);
    EXPECT_LE(worst[7], worst[5] / 2);
}

// Circles of radius 3 to 20: the stored boundary lies closer to each at p = 6 than at p = 3,
// and on average closer as p grows 3 -> 5 -> 7.
TEST(Rasterize, FinerPointsFollowCirclesCloser) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> frac(0, 1);
    double mean[8] = {};
    const int radii = 18;
    for (int radius = 3; radius < 3 + radii; ++radius) {
        SCOPED_TRACE("radius " + std::to_string(radius));
        const int size = 2 * radius + 6;
        const Polyline c =
            circle({radius + 2.5 + frac(rng), radius + 2.5 + frac(rng)}, radius, std::max(64, 16 * radius));
        double d[8] = {};
        for (int p : {3, 5, 6, 7}) {
            const Rasterized r = rasterize({c}, size, size, with_point_bits(p));
            expect_cuts(r, oracle::separated({c}, size, size));
            d[p] = stored_deviation({c}, r);
            mean[p] += d[p] / radii;
        }
        EXPECT_LT(d[6], d[3]);
    }
    EXPECT_LE(mean[5], mean[3]);
    EXPECT_LE(mean[7], mean[5] + 0.002);
}

// Points kept where a polyline ends, turns sharply or meets another are the nearest grid
// point of every grid.
TEST(Rasterize, KeptPointsAreTheNearestGridPointForEveryPointBitCount) {
    const Point a{0.3, 1.37}, b{8.6, 5.81};
    const std::vector<Point> corners = {{2.3, 2.2}, {9.7, 2.4}, {9.6, 8.3}, {2.1, 7.8}};
    const Polyline x1 = {{0.2, 4.3}, {11.7, 5.1}}, x2 = {{6.7, 0.2}, {6.1, 9.7}};
    const double dx = x1[1].x - x1[0].x, dy = x1[1].y - x1[0].y, ex = x2[1].x - x2[0].x, ey = x2[1].y - x2[0].y;
    const double t = ((x2[0].x - x1[0].x) * ey - (x2[0].y - x1[0].y) * ex) / (dx * ey - dy * ex);
    const Point meet{x1[0].x + t * dx, x1[0].y + t * dy};
    auto expect_nearest = [](const Rasterized& r, Point q, int p, const std::string& what) {
        const int tx = int(q.x), ty = int(q.y);
        const Point got = oracle::boundary_point(r.codes, tx, ty);
        EXPECT_DOUBLE_EQ(got.x, tx + nearest_grid(q.x - tx, p)) << what;
        EXPECT_DOUBLE_EQ(got.y, ty + nearest_grid(q.y - ty, p)) << what;
    };
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Rasterized seg = rasterize({{a, b}}, 10, 8, with_point_bits(p));
        expect_nearest(seg, a, p, "end a");
        expect_nearest(seg, b, p, "end b");
        const Rasterized square = rasterize({loop(corners)}, 12, 11, with_point_bits(p));
        EXPECT_EQ(square.report.junctions, 0);
        for (const Point& c : corners) expect_nearest(square, c, p, "corner");
        const Rasterized cross = rasterize({x1, x2}, 12, 10, with_point_bits(p));
        EXPECT_EQ(cross.report.junctions, 1);
        expect_nearest(cross, meet, p, "junction");
    }
}

// The boundary graph of any codes of any p, rasterised again at that p, gives the codes back.
TEST(Rasterize, BoundaryPolylinesOfAnyCodesRasteriseBackToThemForEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p)
        for (unsigned seed = 1; seed <= 3; ++seed) {
            SCOPED_TRACE("p = " + std::to_string(p) + ", seed " + std::to_string(seed));
            Image img = random_bixels(9, 7, 1, 100 * unsigned(p) + seed, p);
            img.canonicalize_codes();
            EXPECT_EQ(oracle::Codes(img.codes()), oracle::canonical(img.codes()));
            const Rasterized r = rasterize(boundary_polylines(img), img.width(), img.height(), with_point_bits(p));
            EXPECT_EQ(oracle::Codes(r.codes), oracle::Codes(img.codes()));
        }
}

TEST(Rasterize, PointBitsOutsideTheRangeAreRefused) {
    for (int p : {-1, 0, 2, 8, 15}) {
        const std::string m = error_of([&] { rasterize({{{0.5, 0.5}, {2.5, 1.5}}}, 4, 4, with_point_bits(p)); });
        EXPECT_NE(m.find("point_bits"), std::string::npos) << m;
        EXPECT_NE(m.find(std::to_string(p)), std::string::npos) << m;
    }
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        const Rasterized none = rasterize({}, 4, 3, with_point_bits(p));
        EXPECT_EQ(none.codes, CodeGrid(4, 3, p));
    }
}

TEST(Rasterize, OutputDoesNotDependOnThreadsForEveryPointBitCount) {
    const Polyline ring = circle({10.3, 9.6}, 6.2, 200);
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        RasterizeOptions one = with_point_bits(p), two = with_point_bits(p);
        one.threads = 1;
        two.threads = 2;
        const Rasterized a = rasterize({ring}, 21, 20, one), b = rasterize({ring}, 21, 20, two);
        EXPECT_EQ(a.codes, b.codes);
        EXPECT_EQ(a.report.max_distance, b.report.max_distance);
        expect_report_matches_codes(a);
    }
}
