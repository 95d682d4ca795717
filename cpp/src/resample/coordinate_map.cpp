#include "bixels/coordinate_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bixels/error.hpp"

namespace bixels {

AffineMap::AffineMap(const std::array<double, 6>& m) : m_(m) {
    for (double v : m_)
        if (!std::isfinite(v)) throw Error("affine map: the matrix has a non-finite entry");
}

AffineMap AffineMap::resize(double scale_x, double scale_y) {
    if (!(scale_x > 0 && scale_y > 0 && std::isfinite(scale_x) && std::isfinite(scale_y)))
        throw Error("resize map: scales must be positive and finite");
    return AffineMap({scale_x, 0, 0.5 * scale_x - 0.5, 0, scale_y, 0.5 * scale_y - 0.5});
}

void AffineMap::apply(double* xy, std::size_t n) const {
    for (std::size_t i = 0; i < n; ++i) {
        const double x = xy[2 * i], y = xy[2 * i + 1];
        xy[2 * i] = m_[0] * x + m_[1] * y + m_[2];
        xy[2 * i + 1] = m_[3] * x + m_[4] * y + m_[5];
    }
}

AffineMap AffineMap::inverse() const {
    // Singularity is judged on the 2 x 2 part scaled to entries of at most 1, so huge entries
    // (whose determinant overflows) are not mistaken for a singular matrix.
    const double scale = std::max({std::abs(m_[0]), std::abs(m_[1]), std::abs(m_[3]), std::abs(m_[4])});
    const double n0 = m_[0] / scale, n1 = m_[1] / scale, n3 = m_[3] / scale, n4 = m_[4] / scale;
    const double det = m_[0] * m_[4] - m_[1] * m_[3];
    if (!(std::abs(n0 * n4 - n1 * n3) > 1e-12))
        throw Error("affine map: the matrix is singular (its 2 x 2 part has determinant " +
                    std::to_string(std::isfinite(det) ? det : 0.0) + ")");
    const auto too_large = [] {
        return Error("affine map: the matrix's entries are too large (or too small) for its inverse to be "
                     "computed in double precision");
    };
    if (!std::isfinite(det) || det == 0) throw too_large();
    const double a = m_[4] / det, b = -m_[1] / det, c = -m_[3] / det, d = m_[0] / det;
    const double e = -(a * m_[2] + b * m_[5]), f = -(c * m_[2] + d * m_[5]);
    for (double v : {a, b, c, d, e, f})
        if (!std::isfinite(v)) throw too_large();
    return AffineMap({a, b, e, c, d, f});
}

DisplacementMap::DisplacementMap(int width, int height, std::vector<double> field)
    : width_(width), height_(height), field_(std::move(field)) {
    if (width < 1 || height < 1)
        throw Error("displacement field: it must be at least 1 x 1");
    if (field_.size() != std::size_t(width) * std::size_t(height) * 2)
        throw Error("displacement field: expected " + std::to_string(height) + " x " +
                    std::to_string(width) + " x 2 values");
    for (std::size_t i = 0; i < field_.size(); ++i)
        if (!std::isfinite(field_[i]))
            throw Error("displacement field: non-finite value at sample (" +
                        std::to_string((i / 2) % std::size_t(width)) + ", " +
                        std::to_string((i / 2) / std::size_t(width)) + ")");
}

void DisplacementMap::apply(double* xy, std::size_t n) const {
    for (std::size_t i = 0; i < n; ++i) {
        const double x = xy[2 * i], y = xy[2 * i + 1];
        if (!(std::isfinite(x) && std::isfinite(y))) {
            xy[2 * i] = xy[2 * i + 1] = NAN;
            continue;
        }
        const double cx = std::clamp(x, 0.0, double(width_ - 1));
        const double cy = std::clamp(y, 0.0, double(height_ - 1));
        const int x0 = std::min(int(cx), std::max(width_ - 2, 0));
        const int y0 = std::min(int(cy), std::max(height_ - 2, 0));
        const int x1 = std::min(x0 + 1, width_ - 1), y1 = std::min(y0 + 1, height_ - 1);
        const double fx = cx - x0, fy = cy - y0;
        for (int k = 0; k < 2; ++k) {
            auto at = [&](int px, int py) { return field_[(std::size_t(py) * width_ + px) * 2 + k]; };
            const double top = at(x0, y0) + fx * (at(x1, y0) - at(x0, y0));
            const double bottom = at(x0, y1) + fx * (at(x1, y1) - at(x0, y1));
            xy[2 * i + k] += top + fy * (bottom - top);
        }
    }
}

}  // namespace bixels
