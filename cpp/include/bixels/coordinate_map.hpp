// Maps between sample coordinate frames, for resizing and warping (paper section 4.2).
//
// A map takes points in one frame (sample (x, y) at the point (x, y), y down) to another,
// a batch at a time, in place: warps give the inverse map (destination to source) to find
// what each output point shows, and push boundaries through the forward map.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace bixels {

class CoordinateMap {
public:
    virtual ~CoordinateMap() = default;
    // Maps n points stored as x0, y0, x1, y1, ... in place. A point the map cannot take
    // (outside a displacement field's reach, say) may come back as NaN.
    virtual void apply(double* xy, std::size_t n) const = 0;
    // False when apply must be called from one thread at a time (a Python callable).
    virtual bool thread_safe() const { return true; }
};

// x' = m[0] x + m[1] y + m[2],  y' = m[3] x + m[4] y + m[5]: a 2 x 3 matrix, row-major.
class AffineMap final : public CoordinateMap {
public:
    explicit AffineMap(const std::array<double, 6>& m);
    static AffineMap identity() { return AffineMap({1, 0, 0, 0, 1, 0}); }
    // Scaling about sample centres: new sample X sits at old (X + 0.5) / s - 0.5, so this
    // is the map old -> new, X = s (x + 0.5) - 0.5, on both axes.
    static AffineMap resize(double scale_x, double scale_y);
    void apply(double* xy, std::size_t n) const override;
    // Throws bixels::Error when the matrix is singular or not finite.
    AffineMap inverse() const;
    const std::array<double, 6>& matrix() const { return m_; }

private:
    std::array<double, 6> m_;
};

// source = p + d(p): displacements d (dx, dy) stored at the destination's sample grid,
// row-major (height, width, 2), interpolated bilinearly between them and clamped at the
// edges. Destination points are in the field's sample coordinates.
class DisplacementMap final : public CoordinateMap {
public:
    // Throws bixels::Error for fields under 1 x 1 or with non-finite entries.
    DisplacementMap(int width, int height, std::vector<double> field);
    void apply(double* xy, std::size_t n) const override;
    int width() const { return width_; }
    int height() const { return height_; }

private:
    int width_, height_;
    std::vector<double> field_;
};

// Any function over batches, for instance a Python callable over coordinate arrays.
class FunctionMap final : public CoordinateMap {
public:
    using Function = std::function<void(double* xy, std::size_t n)>;
    FunctionMap(Function f, bool thread_safe) : f_(std::move(f)), thread_safe_(thread_safe) {}
    void apply(double* xy, std::size_t n) const override { f_(xy, n); }
    bool thread_safe() const override { return thread_safe_; }

private:
    Function f_;
    bool thread_safe_;
};

}  // namespace bixels
