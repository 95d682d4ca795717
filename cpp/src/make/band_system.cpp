#include "make/band_system.hpp"

#include <algorithm>

#include "bixels/parallel.hpp"

namespace bixels {

BandSystem::BandSystem(const DisplayOperator& op, const Image& pixels, const std::vector<bool>& pinned)
    : op_(op), p_(pixels), channels_(pixels.channels()) {
    const std::size_t C = std::size_t(channels_);
    std::vector<std::int32_t> unknown(std::size_t(op.width()) * op.height(), -1);
    std::vector<std::size_t> rows;  // the operator's rows that are equations
    for (std::size_t r = 0; r < op.rows(); ++r) {
        if (!pinned.empty() && pinned[op.row_pixel(r)]) continue;
        unknown[op.row_pixel(r)] = std::int32_t(rows.size());
        rows.push_back(r);
        pixels_.push_back(op.row_pixel(r));
    }
    const std::size_t n = rows.size();
    b_.resize(n * C);
    std::vector<std::size_t> column_count(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = pixels.samples() + std::size_t(pixels_[i]) * C;
        double* b = b_.data() + i * C;
        for (std::size_t c = 0; c < C; ++c) b[c] = p[c];
        bool diagonal = false;
        auto add = [&](std::uint32_t j, double w) {
            a_.column.push_back(j);
            a_.weight.push_back(w);
            ++column_count[j];
        };
        for (std::size_t e = op.row_start(rows[i]); e < op.row_start(rows[i] + 1); ++e) {
            const std::int32_t j = unknown[op.column(e)];
            const double w = op.weight(e);
            if (j < 0) {  // a known sample: moves to the right-hand side
                const float* q = pixels.samples() + std::size_t(op.column(e)) * C;
                for (std::size_t c = 0; c < C; ++c) b[c] -= w * q[c];
            } else {
                add(std::uint32_t(j), std::uint32_t(j) == i ? 1.0 + w : w);
                diagonal |= std::uint32_t(j) == i;
            }
        }
        if (!diagonal) add(std::uint32_t(i), 1.0);
        a_.start.push_back(a_.column.size());
    }
    // The transpose, by counting sort on the columns.
    at_.start.assign(n + 1, 0);
    for (std::size_t j = 0; j < n; ++j) at_.start[j + 1] = at_.start[j] + column_count[j];
    at_.column.resize(a_.column.size());
    at_.weight.resize(a_.weight.size());
    std::vector<std::size_t> fill(at_.start.begin(), at_.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t e = a_.start[i]; e < a_.start[i + 1]; ++e) {
            const std::size_t k = fill[a_.column[e]]++;
            at_.column[k] = std::uint32_t(i);
            at_.weight[k] = a_.weight[e];
        }
}

std::vector<double> BandSystem::start() const {
    const std::size_t C = std::size_t(channels_);
    std::vector<double> x(size() * C);
    for (std::size_t i = 0; i < size(); ++i)
        for (std::size_t c = 0; c < C; ++c) x[i * C + c] = p_.samples()[std::size_t(pixels_[i]) * C + c];
    return x;
}

void BandSystem::product(const Sparse& m, const std::vector<double>& x, std::vector<double>& y,
                         int threads) const {
    const std::size_t C = std::size_t(channels_);
    y.resize(x.size());
    parallel_for(0, size(), threads, 4096, [&](std::size_t r0, std::size_t r1) {
        double sum[16];
        for (std::size_t i = r0; i < r1; ++i) {
            for (std::size_t c0 = 0; c0 < C; c0 += 16) {  // channel blocks: no allocation
                const std::size_t nc = std::min<std::size_t>(16, C - c0);
                std::fill(sum, sum + nc, 0.0);
                for (std::size_t e = m.start[i]; e < m.start[i + 1]; ++e) {
                    const double w = m.weight[e];
                    const double* v = x.data() + std::size_t(m.column[e]) * C + c0;
                    for (std::size_t c = 0; c < nc; ++c) sum[c] += w * v[c];
                }
                std::copy(sum, sum + nc, y.data() + i * C + c0);
            }
        }
    });
}

void BandSystem::multiply(const std::vector<double>& x, std::vector<double>& y, int threads) const {
    product(a_, x, y, threads);
}

void BandSystem::multiply_transpose(const std::vector<double>& x, std::vector<double>& y,
                                    int threads) const {
    product(at_, x, y, threads);
}

void BandSystem::samples(const std::vector<double>& x, Image& out, int /*threads*/) const {
    const std::size_t C = std::size_t(channels_);
    for (std::size_t i = 0; i < size(); ++i)
        for (std::size_t c = 0; c < C; ++c) out.samples()[std::size_t(pixels_[i]) * C + c] = float(x[i * C + c]);
}

void BandSystem::display(const float* samples, float* shown, int /*threads*/) const {
    op_.apply(samples, channels_, shown);
}

}  // namespace bixels
