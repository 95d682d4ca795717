#include "make/area_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "display/bilinear_axis.hpp"
#include "bixels/parallel.hpp"

namespace bixels {

BilinearStencil::BilinearStencil(int size, RenderFilter filter)
    : sub_(std::size_t(size), 0.0), diag_(std::size_t(size), 0.0), super_(std::size_t(size), 0.0) {
    const BilinearAxis axis(size, 1.0, filter, DisplayModel::Area, 0, size);
    for (int u = 0; u < size; ++u)
        for (int k = 0; k < axis.count(u); ++k) {
            const int i = axis.first(u) + k;
            const double w = axis.weights(u)[k];
            if (i == u - 1) sub_[std::size_t(u)] = w;
            else if (i == u) diag_[std::size_t(u)] = w;
            else if (i == u + 1) super_[std::size_t(u)] = w;
            else if (w != 0.0) throw std::logic_error("bixels: the bilinear stencil at scale 1 is not tridiagonal");
        }
    f_ = factor(sub_, diag_, super_);
    // F^T: its row u holds F's super of u - 1 below the diagonal and F's sub of u + 1 above.
    std::vector<double> tsub(std::size_t(size), 0.0), tsuper(std::size_t(size), 0.0);
    for (int u = 0; u < size; ++u) {
        if (u > 0) tsub[std::size_t(u)] = super_[std::size_t(u) - 1];
        if (u + 1 < size) tsuper[std::size_t(u)] = sub_[std::size_t(u) + 1];
    }
    ft_ = factor(tsub, diag_, tsuper);
}

BilinearStencil::Factor BilinearStencil::factor(const std::vector<double>& sub, const std::vector<double>& diag,
                                                const std::vector<double>& super) {
    const std::size_t n = diag.size();
    Factor f{sub, std::vector<double>(n), std::vector<double>(n, 0.0)};
    for (std::size_t u = 0; u < n; ++u) {
        const double pivot = diag[u] - (u > 0 ? sub[u] * f.upper[u - 1] : 0.0);
        f.inv_pivot[u] = 1.0 / pivot;
        f.upper[u] = super[u] * f.inv_pivot[u];
    }
    return f;
}

void BilinearStencil::solve(double* data, std::size_t stride, std::size_t count, bool transpose) const {
    const Factor& f = transpose ? ft_ : f_;
    const std::size_t n = f.inv_pivot.size();
    for (std::size_t j = 0; j < count; ++j) data[j] *= f.inv_pivot[0];
    for (std::size_t u = 1; u < n; ++u) {
        double* x = data + u * stride;
        const double* prev = x - stride;
        const double s = f.sub[u], inv = f.inv_pivot[u];
        for (std::size_t j = 0; j < count; ++j) x[j] = (x[j] - s * prev[j]) * inv;
    }
    for (std::size_t u = n - 1; u-- > 0;) {
        double* x = data + u * stride;
        const double* next = x + stride;
        const double up = f.upper[u];
        for (std::size_t j = 0; j < count; ++j) x[j] -= up * next[j];
    }
}

std::vector<bool> unseen_samples(const DisplayOperator& residue, const Image& pixels, RenderFilter filter) {
    const int W = pixels.width(), H = pixels.height();
    const BilinearStencil fx(W, filter), fy(H, filter);
    // F's weight of pixel (u, v) on sample (x, y), zero beyond the tridiagonal.
    auto along = [](const BilinearStencil& f, int u, int x) {
        return x == u - 1 ? f.sub(u) : x == u ? f.diag(u) : x == u + 1 ? f.super(u) : 0.0;
    };
    auto f_weight = [&](std::uint32_t pixel, std::uint32_t sample) {
        const int u = int(pixel % std::uint32_t(W)), v = int(pixel / std::uint32_t(W));
        const int x = int(sample % std::uint32_t(W)), y = int(sample / std::uint32_t(W));
        return along(fx, u, x) * along(fy, v, y);
    };
    // Column sums of |D|: rows outside the band are F's; band rows F + R, entry by entry.
    std::vector<double> seen(pixels.sample_count(), 0.0);
    std::vector<bool> in_band(pixels.sample_count(), false);
    for (std::size_t i = 0; i < residue.rows(); ++i) in_band[residue.row_pixel(i)] = true;
    for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
            const std::uint32_t p = std::uint32_t(v) * std::uint32_t(W) + std::uint32_t(u);
            if (in_band[p]) continue;
            for (int y = std::max(0, v - 1); y <= std::min(H - 1, v + 1); ++y)
                for (int x = std::max(0, u - 1); x <= std::min(W - 1, u + 1); ++x) {
                    const std::uint32_t q = std::uint32_t(y) * std::uint32_t(W) + std::uint32_t(x);
                    seen[q] += std::abs(f_weight(p, q));
                }
        }
    for (std::size_t i = 0; i < residue.rows(); ++i) {
        const std::uint32_t p = residue.row_pixel(i);
        const int u = int(p % std::uint32_t(W)), v = int(p / std::uint32_t(W));
        // The row of D: F's 3 x 3 and R's entries (which include all of F's samples or not).
        std::uint32_t cols[64];
        double vals[64];
        int n = 0;
        auto add = [&](std::uint32_t q, double w) {
            for (int k = 0; k < n; ++k)
                if (cols[k] == q) return void(vals[k] += w);
            if (n == 64) throw std::logic_error("bixels: a display row reads too many samples");
            cols[n] = q;
            vals[n++] = w;
        };
        for (int y = std::max(0, v - 1); y <= std::min(H - 1, v + 1); ++y)
            for (int x = std::max(0, u - 1); x <= std::min(W - 1, u + 1); ++x) {
                const std::uint32_t q = std::uint32_t(y) * std::uint32_t(W) + std::uint32_t(x);
                add(q, f_weight(p, q));
            }
        for (std::size_t e = residue.row_start(i); e < residue.row_start(i + 1); ++e)
            add(residue.column(e), residue.weight(e));
        for (int k = 0; k < n; ++k) seen[cols[k]] += std::abs(vals[k]);
    }
    constexpr double kUnseen = 1e-9;  // of a weight of order 1: rounding of cancelled terms
    std::vector<bool> unseen(pixels.sample_count(), false);
    bool any = false;
    for (std::size_t q = 0; q < seen.size(); ++q)
        if (seen[q] < kUnseen) unseen[q] = any = true;
    return any ? unseen : std::vector<bool>{};
}

AreaSystem::AreaSystem(const DisplayOperator& residue, const Image& pixels, RenderFilter filter, int threads,
                       const std::vector<bool>& unseen)
    : residue_(residue), p_(pixels), channels_(pixels.channels()), fx_(pixels.width(), filter),
      fy_(pixels.height(), filter), pinned_(residue.rows(), false) {
    const std::size_t C = std::size_t(channels_);
    std::size_t pins = 0;
    for (std::size_t i = 0; i < size(); ++i)
        if (!unseen.empty() && unseen[residue_.row_pixel(i)]) pinned_[i] = true, ++pins;
    if (!unseen.empty() && pins != std::size_t(std::count(unseen.begin(), unseen.end(), true)))
        throw std::logic_error("bixels: an unseen sample outside the band of boundary pixels");
    // b = P_B - [R F^-1 (0, P_outside)]_B; on pinned rows P_j - [F^-1 (0, P_outside)]_j.
    image_.assign(p_.samples(), p_.samples() + p_.sample_count() * C);
    for (std::size_t i = 0; i < size(); ++i)
        std::fill_n(image_.begin() + std::ptrdiff_t(std::size_t(residue_.row_pixel(i)) * C), C, 0.0);
    invert_bilinear(image_, false, threads);
    b_ = start();
    std::vector<double> r(C);
    for (std::size_t i = 0; i < size(); ++i) {
        if (pinned_[i])
            std::copy_n(image_.begin() + std::ptrdiff_t(std::size_t(residue_.row_pixel(i)) * C), C, r.begin());
        else
            residue_row(i, image_.data(), r.data());
        for (std::size_t c = 0; c < C; ++c) b_[i * C + c] -= r[c];
    }
}

std::vector<double> AreaSystem::start() const {
    const std::size_t C = std::size_t(channels_);
    std::vector<double> x(size() * C);
    for (std::size_t i = 0; i < size(); ++i)
        for (std::size_t c = 0; c < C; ++c) x[i * C + c] = p_.samples()[std::size_t(residue_.row_pixel(i)) * C + c];
    return x;
}

template <class T>
void AreaSystem::residue_row(std::size_t i, const T* image, double* out) const {
    const std::size_t C = std::size_t(channels_);
    std::fill(out, out + C, 0.0);
    for (std::size_t e = residue_.row_start(i); e < residue_.row_start(i + 1); ++e) {
        const double w = residue_.weight(e);
        const T* v = image + std::size_t(residue_.column(e)) * C;
        for (std::size_t c = 0; c < C; ++c) out[c] += w * double(v[c]);
    }
}

void AreaSystem::invert_bilinear(std::vector<double>& image, bool transpose, int threads) const {
    const std::size_t W = std::size_t(p_.width()), H = std::size_t(p_.height()), C = std::size_t(channels_);
    // Along x: each row its own C interleaved vectors. Along y: the rows are the steps, a
    // slice of columns per worker.
    parallel_for(0, H, threads, 16, [&](std::size_t y0, std::size_t y1) {
        for (std::size_t y = y0; y < y1; ++y) fx_.solve(image.data() + y * W * C, C, C, transpose);
    });
    parallel_for(0, W, threads, 64, [&](std::size_t x0, std::size_t x1) {
        fy_.solve(image.data() + x0 * C, W * C, (x1 - x0) * C, transpose);
    });
}

void AreaSystem::multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const {
    const std::size_t C = std::size_t(channels_);
    image_.assign(p_.sample_count() * C, 0.0);
    for (std::size_t i = 0; i < size(); ++i)
        std::copy_n(x.begin() + std::ptrdiff_t(i * C), C, image_.begin() + std::ptrdiff_t(std::size_t(residue_.row_pixel(i)) * C));
    invert_bilinear(image_, false, threads);
    y.resize(x.size());
    parallel_for(0, size(), threads, 4096, [&](std::size_t i0, std::size_t i1) {
        double r[16];
        std::vector<double> wide(C > 16 ? C : 0);
        double* out = C > 16 ? wide.data() : r;
        for (std::size_t i = i0; i < i1; ++i) {
            if (pinned_[i]) {
                const double* s = image_.data() + std::size_t(residue_.row_pixel(i)) * C;
                for (std::size_t c = 0; c < C; ++c) y[i * C + c] = s[c];
                continue;
            }
            residue_row(i, image_.data(), out);
            for (std::size_t c = 0; c < C; ++c) y[i * C + c] = x[i * C + c] + out[c];
        }
    });
}

void AreaSystem::multiply_transpose(const std::vector<double>& x, std::vector<double>& y, int threads) const {
    const std::size_t C = std::size_t(channels_);
    image_.assign(p_.sample_count() * C, 0.0);
    for (std::size_t i = 0; i < size(); ++i) {  // R^T x, scattered: the columns of R meet
        if (pinned_[i]) {  // the row picks sample j of F^-1 Y: its transpose puts x_j there
            double* v = image_.data() + std::size_t(residue_.row_pixel(i)) * C;
            for (std::size_t c = 0; c < C; ++c) v[c] += x[i * C + c];
            continue;
        }
        for (std::size_t e = residue_.row_start(i); e < residue_.row_start(i + 1); ++e) {
            double* v = image_.data() + std::size_t(residue_.column(e)) * C;
            for (std::size_t c = 0; c < C; ++c) v[c] += residue_.weight(e) * x[i * C + c];
        }
    }
    invert_bilinear(image_, true, threads);
    y.resize(x.size());
    for (std::size_t i = 0; i < size(); ++i)
        for (std::size_t c = 0; c < C; ++c)
            y[i * C + c] = (pinned_[i] ? 0.0 : x[i * C + c]) + image_[std::size_t(residue_.row_pixel(i)) * C + c];
}

void AreaSystem::samples(const std::vector<double>& x, Image& out, int threads) const {
    const std::size_t C = std::size_t(channels_);
    std::vector<double> image(p_.samples(), p_.samples() + p_.sample_count() * C);
    for (std::size_t i = 0; i < size(); ++i)
        std::copy_n(x.begin() + std::ptrdiff_t(i * C), C, image.begin() + std::ptrdiff_t(std::size_t(residue_.row_pixel(i)) * C));
    invert_bilinear(image, false, threads);
    std::transform(image.begin(), image.end(), out.samples(), [](double v) { return float(v); });
}

void AreaSystem::display(const float* samples, float* shown, int threads) const {
    const std::size_t W = std::size_t(p_.width()), H = std::size_t(p_.height()), C = std::size_t(channels_);
    // F S, separable: along x into a row of doubles, then along y.
    std::vector<double> along_x(W * H * C);
    parallel_for(0, H, threads, 16, [&](std::size_t y0, std::size_t y1) {
        for (std::size_t y = y0; y < y1; ++y)
            for (std::size_t u = 0; u < W; ++u)
                for (std::size_t c = 0; c < C; ++c) {
                    const float* s = samples + (y * W + u) * C + c;
                    double v = fx_.diag(int(u)) * s[0];
                    if (u > 0) v += fx_.sub(int(u)) * s[-std::ptrdiff_t(C)];
                    if (u + 1 < W) v += fx_.super(int(u)) * s[C];
                    along_x[(y * W + u) * C + c] = v;
                }
    });
    parallel_for(0, H, threads, 16, [&](std::size_t v0, std::size_t v1) {
        for (std::size_t v = v0; v < v1; ++v)
            for (std::size_t k = 0; k < W * C; ++k) {
                const double* a = along_x.data() + v * W * C + k;
                double value = fy_.diag(int(v)) * a[0];
                if (v > 0) value += fy_.sub(int(v)) * a[-std::ptrdiff_t(W * C)];
                if (v + 1 < H) value += fy_.super(int(v)) * a[W * C];
                shown[v * W * C + k] = float(value);
            }
    });
    for (std::size_t i = 0; i < size(); ++i) {  // plus R S on the band
        double r[16];
        std::vector<double> wide(C > 16 ? C : 0);
        double* out = C > 16 ? wide.data() : r;
        residue_row(i, samples, out);
        float* o = shown + std::size_t(residue_.row_pixel(i)) * C;
        for (std::size_t c = 0; c < C; ++c) o[c] = float(double(o[c]) + out[c]);
    }
}

}  // namespace bixels
