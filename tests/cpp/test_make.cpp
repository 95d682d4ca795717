#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/make.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/render.hpp"
#include "boundary_oracle.hpp"
#include "error_of.hpp"

using namespace bixels;

namespace {

// Random samples in [0, 1) and the codes of a rasterised circle: closed boundaries, no
// sliver regions.
Image pixels_with_circle(int w, int h, int c, unsigned seed, int p = Code::kPaperPointBits) {
    std::vector<Point> circle;
    for (int k = 0; k < 64; ++k) {
        const double t = 2 * std::acos(-1.0) * k / 64;
        circle.push_back({w * 0.47 + 0.31 * w * std::cos(t), h * 0.52 + 0.33 * h * std::sin(t)});
    }
    circle.push_back(circle.front());
    RasterizeOptions raster;
    raster.point_bits = p;
    const Rasterized r = rasterize({circle}, w, h, raster);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(0, 1);
    std::vector<float> samples(std::size_t(w) * h * c);
    for (float& s : samples) s = value(rng);
    return Image(w, h, c, std::move(samples), r.codes);
}

std::vector<float> values(const Image& img) {
    return std::vector<float>(img.samples(), img.samples() + img.sample_count() * std::size_t(img.channels()));
}

// max |render(img) - target| over the value range of target (1 when it is constant), the
// residual as MakeOptions::tolerance measures it.
double shown_residual(const Image& img, const Image& target, DisplayModel model, RenderFilter filter) {
    RenderOptions opt;
    opt.model = model;
    opt.filter = filter;
    const std::vector<float> shown = render(img, opt);
    const std::vector<float> want = values(target);
    const auto mm = std::minmax_element(want.begin(), want.end());
    const double range = *mm.second > *mm.first ? double(*mm.second) - *mm.first : 1.0;
    double worst = 0;
    for (std::size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(double(shown[i]) - want[i]));
    return worst / range;
}

// The box (1/8, 3/4, 1/8) or tent (1/6, 2/3, 1/6) average of the bilinear interpolant at
// scale 1 along both axes, samples clamped at the edges (spec sections 1 and 6).
std::vector<double> filtered_bilinear(const Image& img, RenderFilter filter) {
    const double side = filter == RenderFilter::Box ? 1.0 / 8 : 1.0 / 6, middle = 1 - 2 * side;
    const double k[3] = {side, middle, side};
    const int w = img.width(), h = img.height(), C = img.channels();
    std::vector<double> out(img.sample_count() * std::size_t(C), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int oy = -1; oy <= 1; ++oy)
                for (int ox = -1; ox <= 1; ++ox) {
                    const float* s = img.sample(std::clamp(x + ox, 0, w - 1), std::clamp(y + oy, 0, h - 1));
                    for (int c = 0; c < C; ++c)
                        out[(std::size_t(y) * w + x) * C + c] += k[oy + 1] * k[ox + 1] * s[c];
                }
    return out;
}

}  // namespace

// render(make(P), scale 1) = P to the reported residual, which is the one computed here from
// the returned samples; the solve stops at the first iteration within the tolerance.
TEST(Make, ReportAgreesWithTheResidualOfTheReturnedSamples) {
    const Image pixels = pixels_with_circle(11, 9, 2, 1);
    const oracle::Cuts cuts = oracle::cuts_of(pixels.codes());
    // Pixels whose display reads a boundary tile: one of the (up to) four tiles at the sample.
    std::size_t near_boundary = 0;
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 11; ++x) {
            bool near = false;
            for (int ty = std::max(0, y - 1); ty <= std::min(7, y); ++ty)
                for (int tx = std::max(0, x - 1); tx <= std::min(9, x); ++tx)
                    near |= oracle::tile_cut_count(cuts, tx, ty) > 0;
            near_boundary += near;
        }
    ASSERT_GT(near_boundary, 30u);
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper})
        for (RenderFilter filter : {RenderFilter::Box, RenderFilter::Tent})
            for (MakeMethod method : {MakeMethod::Gmres, MakeMethod::ConjugateGradient, MakeMethod::Paper}) {
                SCOPED_TRACE(model_name(model) + " " + filter_name(filter) + " " + method_name(method));
                MakeOptions opt;
                opt.model = model;
                opt.filter = filter;
                opt.method = method;
                opt.tolerance = 1e-5;
                std::vector<std::pair<int, double>> progress;
                opt.progress = [&](int it, double res) { progress.emplace_back(it, res); };
                MakeReport report;
                const Image made = make(pixels, opt, &report);

                EXPECT_EQ(made.model(), model);
                EXPECT_EQ(made.channel_names(), pixels.channel_names());
                EXPECT_EQ(made.codes(), pixels.codes());
                const double mine = shown_residual(made, pixels, model, filter);
                EXPECT_NEAR(report.final_residual, mine, 2e-6);
                EXPECT_TRUE(report.converged);
                EXPECT_LE(mine, opt.tolerance + 2e-6);
                EXPECT_EQ(report.method, method);
                EXPECT_EQ(report.unseen_samples, 0u);
                EXPECT_EQ(report.unknowns, model == DisplayModel::Area ? pixels.sample_count() : near_boundary);

                // residuals: the start, then one per iteration, stopping at the first within
                // the tolerance; progress saw each iteration.
                ASSERT_GE(report.residuals.size(), 2u);
                EXPECT_LE(report.residuals.back(), opt.tolerance);
                for (std::size_t k = 0; k + 1 < report.residuals.size(); ++k)
                    EXPECT_GT(report.residuals[k], opt.tolerance) << "iteration " << k;
                ASSERT_EQ(progress.size(), report.residuals.size() - 1);
                for (std::size_t k = 0; k < progress.size(); ++k) {
                    EXPECT_EQ(progress[k].first, int(k + 1));
                    EXPECT_EQ(progress[k].second, report.residuals[k + 1]);
                }
                EXPECT_GE(report.operator_applications, progress.size());
                // The paper's iteration, and every method under the model Paper, starts from S = P.
                if (model == DisplayModel::Paper || method == MakeMethod::Paper)
                    EXPECT_NEAR(report.residuals[0], shown_residual(pixels, pixels, model, filter), 2e-6);
                if (method == MakeMethod::Paper)
                    EXPECT_EQ(report.operator_applications, report.residuals.size());
            }
}

TEST(Make, WithoutBoundariesTheAreaModelInvertsTheFiltersStencil) {
    for (RenderFilter filter : {RenderFilter::Box, RenderFilter::Tent}) {
        SCOPED_TRACE(filter_name(filter));
        Image pixels(9, 7, 2);
        std::mt19937 rng(2);
        std::uniform_real_distribution<float> value(-1, 3);
        for (std::size_t i = 0; i < pixels.sample_count() * 2; ++i) pixels.samples()[i] = value(rng);
        MakeOptions opt;
        opt.filter = filter;
        opt.tolerance = 1e-7;
        MakeReport report;
        const Image made = make(pixels, opt, &report);
        EXPECT_TRUE(report.converged);
        EXPECT_EQ(report.unknowns, pixels.sample_count());
        const std::vector<double> shown = filtered_bilinear(made, filter);
        for (std::size_t i = 0; i < shown.size(); ++i) EXPECT_NEAR(shown[i], pixels.samples()[i], 4 * 1e-6) << i;

        // A constant image is its own deconvolution.
        Image flat(9, 7, 1);
        std::fill(flat.samples(), flat.samples() + flat.sample_count(), 0.625f);
        const Image made_flat = make(flat, opt);
        for (std::size_t i = 0; i < flat.sample_count(); ++i) EXPECT_FLOAT_EQ(made_flat.samples()[i], 0.625f) << i;
    }
}

// Under the model Paper the display without boundaries is the samples: nothing to solve.
TEST(Make, WithoutBoundariesThePaperModelReturnsThePixels) {
    Image pixels(8, 6, 3);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> value(0, 1);
    for (std::size_t i = 0; i < pixels.sample_count() * 3; ++i) pixels.samples()[i] = value(rng);
    MakeOptions opt;
    opt.model = DisplayModel::Paper;
    MakeReport report;
    const Image made = make(pixels, opt, &report);
    EXPECT_EQ(values(made), values(pixels));
    EXPECT_EQ(report.unknowns, 0u);
    EXPECT_EQ(report.residuals, std::vector<double>{0.0});
    EXPECT_TRUE(report.converged);
}

// Pixels formed by displaying a bixel image are made back into (nearly) its samples: D is
// well conditioned for closed boundaries without slivers.
TEST(Make, RecoversTheSamplesThatFormedThePixels) {
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper}) {
        SCOPED_TRACE(model_name(model));
        Image truth = pixels_with_circle(12, 10, 1, 7);
        truth.set_model(model);
        const std::vector<float> shown = render(truth, RenderOptions{});
        const Image pixels(12, 10, 1, shown, truth.codes());
        MakeOptions opt;
        opt.model = model;
        opt.tolerance = 1e-8;
        MakeReport report;
        const Image made = make(pixels, opt, &report);
        EXPECT_TRUE(report.converged);
        for (std::size_t i = 0; i < truth.sample_count(); ++i)
            EXPECT_NEAR(made.samples()[i], truth.samples()[i], 1e-4) << "sample " << i;
    }
}

TEST(Make, SolversAgree) {
    const Image pixels = pixels_with_circle(10, 9, 1, 11);
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper}) {
        SCOPED_TRACE(model_name(model));
        MakeOptions opt;
        opt.model = model;
        opt.tolerance = 1e-8;
        std::vector<std::vector<float>> results;
        for (MakeMethod method : {MakeMethod::Gmres, MakeMethod::ConjugateGradient, MakeMethod::Paper}) {
            opt.method = method;
            results.push_back(values(make(pixels, opt)));
        }
        for (std::size_t m = 1; m < results.size(); ++m)
            for (std::size_t i = 0; i < results[0].size(); ++i) EXPECT_NEAR(results[m][i], results[0][i], 1e-4);
    }
}

// A sample whose region is a sliver no supersample falls in: all four edges cut, and the
// points of the four tiles around it pushed into its corner, leaving it the square of 1/16
// around it. No pixel's display weighs it, so make keeps its pixel value.
TEST(Make, SampleNoDisplayWeighsKeepsItsPixelValue) {
    const int w = 7, h = 6, x = 3, y = 2;
    Image pixels = pixels_with_circle(w, h, 1, 3);
    for (int yy = 0; yy < h; ++yy)
        for (int xx = 0; xx < w; ++xx) pixels.set_code(xx, yy, Code());
    pixels.set_code(x - 1, y - 1, Code::make(true, true, 7, 7, 3));
    pixels.set_code(x, y - 1, Code::make(false, true, 0, 7, 3));  // V cut: (x, y-1)-(x, y)
    pixels.set_code(x - 1, y, Code::make(true, false, 7, 0, 3));  // H cut: (x-1, y)-(x, y)
    pixels.set_code(x, y, Code::make(false, false, 0, 0, 3));
    MakeReport report;
    const Image made = make(pixels, {}, &report);
    EXPECT_EQ(report.unseen_samples, 1u);
    EXPECT_EQ(report.unknowns, pixels.sample_count() - 1);
    EXPECT_EQ(made.sample(x, y)[0], pixels.sample(x, y)[0]);
    // Unseen indeed: the display does not change with it.
    Image changed = made;
    changed.sample(x, y)[0] += 10.0f;
    const std::vector<float> a = render(made, RenderOptions{}), b = render(changed, RenderOptions{});
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5) << "pixel " << i;
    EXPECT_NEAR(report.final_residual, shown_residual(made, pixels, DisplayModel::Area, RenderFilter::Box), 2e-6);
}

TEST(Make, IterationLimitIsReportedNotHidden) {
    const Image pixels = pixels_with_circle(10, 8, 1, 5);
    MakeOptions opt;
    opt.method = MakeMethod::Paper;
    opt.max_iterations = 2;
    opt.tolerance = 1e-12;
    MakeReport report;
    const Image made = make(pixels, opt, &report);
    EXPECT_EQ(report.residuals.size(), 3u);
    EXPECT_FALSE(report.converged);
    const double mine = shown_residual(made, pixels, DisplayModel::Area, RenderFilter::Box);
    EXPECT_GT(mine, 1e-4);
    EXPECT_NEAR(report.final_residual, mine, 2e-6);
}

TEST(Make, WriteIntoFormReplacesTheDestination) {
    const Image pixels = pixels_with_circle(9, 8, 3, 6);
    Image dst(2, 2, 1);
    MakeReport report;
    make(dst, pixels, {}, &report);
    MakeReport other;
    const Image made = make(pixels, {}, &other);
    EXPECT_EQ(dst.width(), 9);
    EXPECT_EQ(dst.height(), 8);
    EXPECT_EQ(dst.channels(), 3);
    EXPECT_EQ(values(dst), values(made));
    EXPECT_EQ(report.residuals, other.residuals);
}

TEST(Make, ProgressErrorsPropagate) {
    const Image pixels = pixels_with_circle(8, 8, 1, 2);
    MakeOptions opt;
    opt.progress = [](int it, double) {
        if (it == 2) throw std::runtime_error("stop here");
    };
    EXPECT_THROW(make(pixels, opt), std::runtime_error);
}

TEST(Make, BadInputThrowsNamingTheProblem) {
    std::string m = error_of([] { make(Image()); });
    EXPECT_NE(m.find("empty"), std::string::npos) << m;

    Image pixels = pixels_with_circle(8, 7, 2, 1);
    pixels.sample(3, 2)[1] = std::nanf("");
    m = error_of([&] { make(pixels); });
    EXPECT_NE(m.find("column 3, row 2, channel 1"), std::string::npos) << m;
    pixels.sample(3, 2)[1] = 0;
    pixels.sample(0, 6)[0] = -HUGE_VALF;
    m = error_of([&] { make(pixels); });
    EXPECT_NE(m.find("column 0, row 6, channel 0"), std::string::npos) << m;
    pixels.sample(0, 6)[0] = 0;

    auto with = [&](const std::function<void(MakeOptions&)>& set) {
        MakeOptions opt;
        set(opt);
        return error_of([&] { make(pixels, opt); });
    };
    for (double t : {0.0, -1.0, double(std::nanf("")), HUGE_VAL}) {
        m = with([&](MakeOptions& o) { o.tolerance = t; });
        EXPECT_NE(m.find("tolerance"), std::string::npos) << m;
    }
    m = with([](MakeOptions& o) { o.max_iterations = -1; });
    EXPECT_NE(m.find("max_iterations"), std::string::npos) << m;
    for (double s : {0.0, 2.0, -0.5}) {
        m = with([&](MakeOptions& o) { o.step = s; });
        EXPECT_NE(m.find("step"), std::string::npos) << m;
    }
    m = with([](MakeOptions& o) { o.supersample = 0; });
    EXPECT_NE(m, "no error");
}

// Codes of any p (spec section 2a): make keeps them, and recovers the samples that formed
// the pixels as it does for the paper's byte.
TEST(Make, KeepsTheCodesAndRecoversTheSamplesForEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Image truth = pixels_with_circle(12, 10, 1, 7, p);
        ASSERT_EQ(truth.point_bits(), p);
        ASSERT_TRUE(truth.has_boundaries());
        const std::vector<float> shown = render(truth, RenderOptions{});
        const Image pixels(12, 10, 1, shown, truth.codes());
        MakeOptions opt;
        opt.tolerance = 1e-8;
        MakeReport report;
        const Image made = make(pixels, opt, &report);
        EXPECT_TRUE(report.converged);
        EXPECT_EQ(made.point_bits(), p);
        EXPECT_EQ(made.codes(), truth.codes());
        for (std::size_t i = 0; i < truth.sample_count(); ++i)
            EXPECT_NEAR(made.samples()[i], truth.samples()[i], 1e-4) << "sample " << i;
    }
}
