#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bixels/coordinate_map.hpp"
#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/resample.hpp"
#include "bixels/resize.hpp"
#include "boundary_oracle.hpp"
#include "random_bixels.hpp"
#include "error_of.hpp"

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

namespace {

// The 1-D weights of the area average of the linear interpolant (samples clamped beyond the
// ends, spec section 1) over [a, b], per sample: the integrals of the hat functions.
std::vector<double> area_weights(double a, double b, int n) {
    auto hat_integral = [](double u) {  // of max(0, 1 - |t|) from -infinity to u
        if (u <= -1) return 0.0;
        if (u <= 0) return (u + 1) * (u + 1) / 2;
        if (u <= 1) return 1 - (1 - u) * (1 - u) / 2;
        return 1.0;
    };
    std::vector<double> w(std::size_t(n), 0.0);
    w[0] += std::max(0.0, std::min(b, 0.0) - a);                         // clamped below
    w[std::size_t(n - 1)] += std::max(0.0, b - std::max(a, double(n - 1)));  // and above
    const double lo = std::max(a, 0.0), hi = std::min(b, double(n - 1));
    if (lo < hi) {
        // The end samples' hats are cut off at the ends: what lies beyond is counted above.
        for (int k = 0; k < n; ++k) w[std::size_t(k)] += hat_integral(hi - k) - hat_integral(lo - k);
    }
    for (double& x : w) x /= b - a;
    return w;
}

double bilinear(const Image& img, double x, double y, int c) {
    x = std::clamp(x, 0.0, double(img.width() - 1));
    y = std::clamp(y, 0.0, double(img.height() - 1));
    const int x0 = std::min(int(x), img.width() - 2), y0 = std::min(int(y), img.height() - 2);
    const double fx = x - x0, fy = y - y0;
    return (1 - fx) * (1 - fy) * img.sample(x0, y0)[c] + fx * (1 - fy) * img.sample(x0 + 1, y0)[c] +
           fx * fy * img.sample(x0 + 1, y0 + 1)[c] + (1 - fx) * fy * img.sample(x0, y0 + 1)[c];
}

Image boundary_free(int w, int h, int c, unsigned seed) {
    Image img = random_bixels(w, h, c, seed);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.set_code(x, y, Code(Code::no_boundary(img.point_bits()), img.point_bits()));
    return img;
}

}  // namespace

TEST(Resize, SizesRoundHalvesUpAndRefuseImagesUnderTwoByTwo) {
    int w, h;
    resize_size(Image(33, 47, 1), 2.5, 1.5, w, h);  // 82.5 and 70.5
    EXPECT_EQ(w, 83);
    EXPECT_EQ(h, 71);
    resize_size(Image(3, 5, 1), 0.5, 0.5, w, h);  // 1.5 and 2.5
    EXPECT_EQ(w, 2);
    EXPECT_EQ(h, 3);
    const Image small(3, 5, 1);
    EXPECT_NE(error_of([&] { resize_size(small, 0.3, 1, w, h); }).find("2 x 2"), std::string::npos);
    EXPECT_NE(error_of([&] { resize_size(small, -1, 1, w, h); }), "no error");
    EXPECT_NE(error_of([&] { resize_size(small, 1, std::nan(""), w, h); }), "no error");
    EXPECT_NE(error_of([&] { resize_to(small, 1, 4); }).find("2 x 2"), std::string::npos);
    EXPECT_NE(error_of([&] { resize_to(Image(1, 5, 1), 4, 4); }).find("2 x 2"), std::string::npos);
}

// New sample X sits at source (X + 0.5) / s - 0.5 (resize.hpp): where the image grows,
// without boundaries, it is the bilinear interpolant there.
TEST(Resize, EnlargingWithoutBoundariesIsTheBilinearInterpolantAtTheNewPositions) {
    const Image src = boundary_free(7, 5, 2, 3);
    const Image out = resize(src, 2.5, 1.6);
    ASSERT_EQ(out.width(), 18);  // 17.5, halves up
    ASSERT_EQ(out.height(), 8);
    EXPECT_FALSE(out.has_boundaries());
    EXPECT_EQ(out.model(), src.model());
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x)
            for (int c = 0; c < 2; ++c)
                EXPECT_NEAR(out.sample(x, y)[c], bilinear(src, (x + 0.5) / 2.5 - 0.5, (y + 0.5) / 1.6 - 0.5, c), 1e-5)
                    << x << ", " << y;
}

// Reducing by a whole factor averages each new sample's footprint, a square of the factor's
// side around its source position; without boundaries that is the exact area average of
// the bilinear surface (footprint_density's even default).
TEST(Resize, ReducingWithoutBoundariesByWholeFactorsIsTheAreaAverage) {
    for (int factor : {2, 3}) {
        SCOPED_TRACE(factor);
        const Image src = boundary_free(12, 6, 1, 4);
        ResizeReport report;
        const Image out = resize(src, 1.0 / factor, 1.0 / factor, {}, &report);
        ASSERT_EQ(out.width(), 12 / factor);
        ASSERT_EQ(out.height(), 6 / factor);
        EXPECT_EQ(report.averaged_samples, (long long)out.sample_count());
        EXPECT_EQ(report.region_limited_samples, 0);
        for (int y = 0; y < out.height(); ++y)
            for (int x = 0; x < out.width(); ++x) {
                const double cx = (x + 0.5) * factor - 0.5, cy = (y + 0.5) * factor - 0.5;
                const std::vector<double> wx = area_weights(cx - factor / 2.0, cx + factor / 2.0, 12);
                const std::vector<double> wy = area_weights(cy - factor / 2.0, cy + factor / 2.0, 6);
                double expected = 0;
                for (int j = 0; j < 6; ++j)
                    for (int i = 0; i < 12; ++i) expected += wx[std::size_t(i)] * wy[std::size_t(j)] * src.sample(i, j)[0];
                EXPECT_NEAR(out.sample(x, y)[0], expected, 1e-5) << x << ", " << y;
            }
    }
}

// A straight boundary x = 4.7 between two constant regions: resized, every new sample keeps
// the value of its own side, and the new codes cut exactly where the mapped line
// x' = s (4.7 + 0.5) - 0.5 crosses the new grid.
TEST(Resize, NoValueMixesAcrossABoundaryAndTheBoundaryMovesWithTheMap) {
    const int w = 12, h = 10;
    const double line_x = 4.7;
    const Rasterized r = rasterize({{{line_x, -1}, {line_x, h + 1.0}}}, w, h);
    std::vector<float> samples(std::size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) samples[std::size_t(y) * w + x] = x < line_x ? 0.2f : 0.9f;
    const Image src(w, h, 1, samples, r.codes);
    for (double s : {2.0, 1.5, 0.5}) {
        SCOPED_TRACE(s);
        ResizeReport report;
        const Image out = resize(src, s, 0.7, {}, &report);
        const double mapped = s * (line_x + 0.5) - 0.5;
        const oracle::Cuts cuts = oracle::cuts_of(out.codes());
        for (int y = 0; y < out.height(); ++y)
            for (int x = 0; x < out.width(); ++x) {
                EXPECT_FLOAT_EQ(out.sample(x, y)[0], x < mapped ? 0.2f : 0.9f) << x << ", " << y;
                EXPECT_FALSE(cuts.v_cut(x, y)) << x << ", " << y;
                EXPECT_EQ(cuts.h_cut(x, y), x + 1 < out.width() && x < mapped && mapped < x + 1) << x << ", " << y;
            }
        for (int ty = 0; ty + 1 < out.height(); ++ty)
            EXPECT_LE(std::abs(oracle::boundary_point(out.codes(), int(mapped), ty).x - mapped),
                      1.0 / 16 + s / 16);  // the source's own rounding, scaled, and the new one
        if (s < 1) EXPECT_GT(report.region_limited_samples, 0);
        EXPECT_EQ(report.raster.junctions, 0);
    }
}

// At scale 1 every new sample sits on its source sample and the boundary graph rasterises
// back to the same codes.
TEST(Resize, ScaleOneKeepsTheImage) {
    Image src = random_bixels(9, 7, 2, 12);
    src.canonicalize_codes();
    const Image out = resize(src, 1, 1);
    ASSERT_EQ(out.width(), 9);
    ASSERT_EQ(out.height(), 7);
    EXPECT_EQ(out.codes(), src.codes());
    for (std::size_t i = 0; i < src.sample_count() * 2; ++i) EXPECT_NEAR(out.samples()[i], src.samples()[i], 1e-6);
}

// Enlarging with boundaries: each new sample is the source evaluated, region by region, at
// its position; the write-into form gives the same.
TEST(Resize, EnlargedSamplesAreTheSourceEvaluatedAtTheNewPositions) {
    const Image src = random_bixels(8, 6, 2, 13);
    const Image out = resize_to(src, 20, 15);
    for (int y = 0; y < 15; ++y)
        for (int x = 0; x < 20; ++x) {
            float v[2];
            evaluate(src, (x + 0.5) / 2.5 - 0.5, (y + 0.5) / 2.5 - 0.5, v);
            for (int c = 0; c < 2; ++c) EXPECT_NEAR(out.sample(x, y)[c], v[c], 1e-6) << x << ", " << y;
        }
    Image dst(20, 15, 1);
    resize(dst, src);
    EXPECT_TRUE(std::equal(dst.samples(), dst.samples() + 20 * 15 * 2, out.samples()));
    EXPECT_EQ(dst.codes(), out.codes());
}

// Spec section 2a: the new codes keep the source's point bits unless ResampleOptions::point_bits
// names others; the moved straight boundary is then as close as the source's rounding
// (scaled) and the new grid's allow.
TEST(Resize, KeepsTheSourcesPointBitsUnlessToldOtherwise) {
    const int w = 12, h = 10;
    const double line_x = 4.7;
    std::vector<float> samples(std::size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) samples[std::size_t(y) * w + x] = x < line_x ? 0.2f : 0.9f;
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        RasterizeOptions raster;
        raster.point_bits = p;
        const Rasterized r = rasterize({{{line_x, -1}, {line_x, h + 1.0}}}, w, h, raster);
        const Image src(w, h, 1, samples, r.codes);
        ASSERT_EQ(src.point_bits(), p);
        for (int q : {0, 3, 5, 7}) {
            SCOPED_TRACE("source p = " + std::to_string(p) + ", point_bits option " + std::to_string(q));
            const int want = q ? q : p;
            ResampleOptions opt;
            opt.point_bits = q;
            opt.raster.point_bits = 3 + (p + 1) % 5;  // replaced by the above
            for (double s : {1.5, 0.5}) {
                const Image out = resize(src, s, 0.7, opt);
                EXPECT_EQ(out.point_bits(), want) << "scale " << s;
                EXPECT_EQ(out.codes().point_bits(), want);
                const double mapped = s * (line_x + 0.5) - 0.5;
                const oracle::Cuts cuts = oracle::cuts_of(out.codes());
                for (int y = 0; y < out.height(); ++y)
                    for (int x = 0; x < out.width(); ++x) {
                        EXPECT_FALSE(cuts.v_cut(x, y)) << x << ", " << y;
                        EXPECT_EQ(cuts.h_cut(x, y), x + 1 < out.width() && x < mapped && mapped < x + 1) << x << ", " << y;
                    }
                const double tolerance = s * 0.5 / (1 << p) + 0.5 / (1 << want);
                for (int ty = 0; ty + 1 < out.height(); ++ty)
                    EXPECT_LE(std::abs(oracle::boundary_point(out.codes(), int(mapped), ty).x - mapped), tolerance + 1e-12)
                        << "scale " << s << ", tile row " << ty;
            }
            // The write-into form too: the destination's own point bits do not matter.
            Image dst(18, 7, 1, 3 + p % 5);
            resize(dst, src, opt);
            EXPECT_EQ(dst.point_bits(), want);
            EXPECT_EQ(dst.codes(), resize_to(src, 18, 7, opt).codes());
        }
    }
}

// At scale 1 codes of any p come back as they were.
TEST(Resize, ScaleOneKeepsTheCodesOfEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        Image src = random_bixels(9, 7, 1, 70 + unsigned(p), p);
        src.canonicalize_codes();
        const Image out = resize(src, 1, 1);
        EXPECT_EQ(oracle::Codes(out.codes()), oracle::Codes(src.codes()));
    }
}

TEST(Resize, PointBitsOutsideTheRangeAreRefused) {
    const Image src = random_bixels(6, 5, 1, 3);
    for (int p : {-1, 1, 2, 8, 16}) {
        ResampleOptions opt;
        opt.point_bits = p;
        const std::string m = error_of([&] { resize(src, 2, 2, opt); });
        EXPECT_NE(m.find("point_bits"), std::string::npos) << m;
    }
}
