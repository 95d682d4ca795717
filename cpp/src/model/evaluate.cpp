#include "bixels/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bixels/error.hpp"
#include "bixels/parallel.hpp"

namespace bixels {

namespace {

inline void fill_nan(float* out, int channels) {
    std::fill(out, out + channels, std::numeric_limits<float>::quiet_NaN());
}

inline void apply_patch(const Image& img, const TilePoint& t, const PatchMatrix& m, float* out) {
    const int C = img.channels();
    double w[kNeighbourhood];
    patch_weights(m, t.dx, t.dy, w);
    double acc[16];
    double* sum = C <= 16 ? acc : nullptr;
    // Wide images accumulate channel by channel to stay allocation-free.
    if (sum) std::fill(sum, sum + C, 0.0);
    else std::fill(out, out + C, 0.0f);
    for (int n = 0; n < kNeighbourhood; ++n) {
        if (!(m.used & (1u << n)) || w[n] == 0.0) continue;
        const float* s = img.sample(t.tx + (n & 3) - 1, t.ty + (n >> 2) - 1);
        if (sum)
            for (int ch = 0; ch < C; ++ch) sum[ch] += w[n] * s[ch];
        else
            for (int ch = 0; ch < C; ++ch) out[ch] += float(w[n] * s[ch]);
    }
    if (sum)
        for (int ch = 0; ch < C; ++ch) out[ch] = float(sum[ch]);
}

}  // namespace

TilePoint locate(const Image& img, double px, double py) {
    TilePoint t;
    locate_axis(px, img.width(), t.tx, t.dx);
    locate_axis(py, img.height(), t.ty, t.dy);
    return t;
}

TilePoint patch_at(const Image& img, double px, double py, PatchMatrix& out, Region* region) {
    if (img.width() < 2 || img.height() < 2)
        throw Error("a bixel image needs at least 2 x 2 samples to have tiles");
    if (!std::isfinite(px) || !std::isfinite(py)) throw Error("point coordinates must be finite");
    const TilePoint t = locate(img, px, py);
    const TileGeometry g = tile_geometry(img, t.tx, t.ty);
    const Region r = region_at(g, t.dx, t.dy);
    build_patch(img, t.tx, t.ty, g, r, out);
    if (region) *region = r;
    return t;
}

void evaluate(const Image& img, double px, double py, float* out) {
    if (std::isnan(px) || std::isnan(py)) return fill_nan(out, img.channels());
    const TilePoint t = locate(img, px, py);
    // Images one sample wide or high have no tiles, so no boundaries: linear along the line.
    if (img.width() < 2 || img.height() < 2) return bilinear_at(img, t, out);
    const TileGeometry g = tile_geometry(img, t.tx, t.ty);
    if (!g.cut_sides) return bilinear_at(img, t, out);
    PatchMatrix m;
    build_patch(img, t.tx, t.ty, g, region_at(g, t.dx, t.dy), m);
    apply_patch(img, t, m, out);
}

void evaluate_bilinear(const Image& img, double px, double py, float* out) {
    if (std::isnan(px) || std::isnan(py)) return fill_nan(out, img.channels());
    bilinear_at(img, locate(img, px, py), out);
}

void evaluate(const Image& img, const double* points, std::size_t n, float* out, int threads) {
    const std::size_t C = std::size_t(img.channels());
    parallel_for(0, n, threads, 1 << 14, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) evaluate(img, points[2 * i], points[2 * i + 1], out + i * C);
    });
}

std::vector<float> evaluate(const Image& img, const std::vector<double>& points, int threads) {
    if (points.size() % 2) throw Error("points must hold (x, y) pairs");
    std::vector<float> out(points.size() / 2 * std::size_t(img.channels()));
    evaluate(img, points.data(), points.size() / 2, out.data(), threads);
    return out;
}

}  // namespace bixels
