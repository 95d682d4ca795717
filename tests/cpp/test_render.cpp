#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bixels/display_operator.hpp"
#include "bixels/error.hpp"
#include "bixels/make.hpp"
#include "bixels/output_size.hpp"
#include "bixels/render.hpp"
#include "random_bixels.hpp"

using namespace bixels;

namespace {

float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
    float m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

}  // namespace

TEST(Render, StripsEqualTheWholeRender) {
    const Image img = random_bixels(13, 9, 3, 1);
    RenderOptions opt;
    opt.scale = 4.3;
    const std::vector<float> whole = render(img, opt);
    std::vector<float> joined;
    int next = 0;
    render_strips(img, opt, 5, [&](int y0, int rows, const float* data) {
        EXPECT_EQ(y0, next);
        EXPECT_LE(rows, 5);
        next += rows;
        int w, h;
        render_size(img, opt.scale, w, h);
        joined.insert(joined.end(), data, data + std::size_t(rows) * w * 3);
    });
    EXPECT_EQ(joined, whole);
}

TEST(Render, RoiWritesTheCropOfTheWholeRender) {
    const Image img = random_bixels(8, 6, 2, 2);
    RenderOptions opt;
    opt.scale = 2.5;
    opt.filter = RenderFilter::Box;
    int w, h;
    render_size(img, opt.scale, w, h);
    const std::vector<float> whole = render(img, opt);
    const RenderRoi roi{3, 2, 17, 11};
    std::vector<float> part(std::size_t(roi.width()) * roi.height() * 2);
    render(part.data(), img, opt, roi);
    for (int y = roi.y0; y < roi.y1; ++y)
        for (int x = roi.x0; x < roi.x1; ++x)
            for (int c = 0; c < 2; ++c)
                EXPECT_EQ(part[(std::size_t(y - roi.y0) * roi.width() + (x - roi.x0)) * 2 + c],
                          whole[(std::size_t(y) * w + x) * 2 + c]);
}

TEST(Render, RejectsBadOptions) {
    const Image img = random_bixels(4, 4, 1, 3);
    RenderOptions opt;
    opt.scale = -1;
    EXPECT_THROW(render(img, opt), Error);
    opt.scale = 2;
    opt.supersample = 0;
    EXPECT_THROW(render(img, opt), Error);
    opt.supersample = 4;
    std::vector<float> out(4);
    EXPECT_THROW(render(out.data(), img, opt, RenderRoi{0, 0, 9, 1}), Error);
    EXPECT_THROW(render_strips(img, opt, 0, [](int, int, const float*) {}), Error);
}

TEST(DisplayOperator, AppliesAsRenderAtScaleOne) {
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper})
        for (RenderFilter filter : {RenderFilter::Tent, RenderFilter::Box})
            for (int q : {1, 3, 4}) {
                const Image img = random_bixels(11, 10, 3, 4 + unsigned(q));
                const DisplayOperator op(img, filter, q, 0, model);
                EXPECT_GT(op.rows(), 0u);
                std::vector<float> applied(img.sample_count() * 3);
                op.apply(img.samples(), 3, applied.data());
                RenderOptions opt;
                opt.filter = filter;
                opt.supersample = q;
                opt.model = model;
                EXPECT_LT(max_difference(applied, render(img, opt)), 2e-6f);
            }
}

TEST(DisplayOperator, PaperModelIsEmptyWithoutBoundaries) {
    Image img(6, 5, 1);
    EXPECT_EQ(DisplayOperator(img, RenderFilter::Box, 4, 0, DisplayModel::Paper).rows(), 0u);
    EXPECT_EQ(DisplayOperator(img, RenderFilter::Box, 4, 0, DisplayModel::Area).rows(), img.sample_count());
}

TEST(Make, DisplayOfTheResultReproducesThePixels) {
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper})
        for (MakeMethod method : {MakeMethod::Gmres, MakeMethod::ConjugateGradient, MakeMethod::Paper}) {
            const Image pixels = random_bixels(12, 9, 2, 9);
            MakeOptions opt;
            opt.method = method;
            opt.model = model;
            MakeReport report;
            const Image made = make(pixels, opt, &report);
            EXPECT_TRUE(report.converged);
            EXPECT_EQ(made.model(), model);
            const std::vector<float> shown = render(made, RenderOptions{});  // with the image's model
            const std::vector<float> target(pixels.samples(), pixels.samples() + shown.size());
            EXPECT_LT(max_difference(shown, target), 1e-5f);
            EXPECT_GT(report.residuals.size(), 1u);
        }
}

TEST(DisplayOperator, AreaModelAveragesTheBilinearInterpolant) {
    Image img(7, 6, 1);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> value(0, 1);
    for (std::size_t k = 0; k < img.sample_count(); ++k) img.samples()[k] = value(rng);
    const DisplayOperator op(img, RenderFilter::Box, 4, 0, DisplayModel::Area);
    EXPECT_EQ(op.rows(), img.sample_count());
    std::vector<float> out(img.sample_count());
    op.apply(img.samples(), 1, out.data());
    // The box average of the bilinear interpolant over an interior pixel: 1/8, 3/4, 1/8 per axis.
    const double k[3] = {0.125, 0.75, 0.125};
    for (int y = 1; y < 5; ++y)
        for (int x = 1; x < 6; ++x) {
            double expected = 0;
            for (int oy = -1; oy <= 1; ++oy)
                for (int ox = -1; ox <= 1; ++ox) expected += k[oy + 1] * k[ox + 1] * img.sample(x + ox, y + oy)[0];
            EXPECT_NEAR(out[std::size_t(y) * 7 + x], expected, 1e-6);
        }
}

TEST(OutputSize, RoundsHalvesUpAndRefusesWhatHasNoPixels) {
    EXPECT_EQ(scaled_size(3, 0.5, "render"), 2);    // 1.5
    EXPECT_EQ(scaled_size(33, 2.5, "render"), 83);  // 82.5
    EXPECT_EQ(scaled_size(47, 1.5, "render"), 71);  // 70.5
    EXPECT_EQ(scaled_size(10, 0.14, "render"), 1);  // 1.4
    EXPECT_THROW(scaled_size(10, 0.04, "render"), Error);
    EXPECT_THROW(scaled_size(10, -1.0, "render"), Error);
    EXPECT_THROW(scaled_size(1 << 20, 1e6, "render"), Error);
    int w, h;
    render_size(Image(47, 33, 1), 2.5, w, h);
    EXPECT_EQ(w, 118);
    EXPECT_EQ(h, 83);
}
