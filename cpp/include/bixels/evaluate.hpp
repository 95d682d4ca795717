// Evaluating a bixel image anywhere (spec sections 1 and 5). Points are in sample
// coordinates: sample (x, y) sits at (x, y); points outside [0, W-1] x [0, H-1] take the
// value at the nearest point of that rectangle. A NaN coordinate gives NaN values.
//
// NaN and infinite sample values are kept and evaluated by IEEE arithmetic, but stay where
// they are read: the value at a point reads only the samples its patch gives a non-zero
// weight there (samples of weight zero, for instance the neighbours of a point lying on a
// sample, are skipped), so a non-finite sample makes the values non-finite exactly at the
// points whose patch reads it, in its channel only. render() adds the residue to the
// boundary-free bilinear image, so there a non-finite sample reaches the output pixels
// whose filter footprint meets a tile reading it: the tiles it is a corner of and those
// extrapolating from it across an intact sample edge.
#pragma once

#include <cstddef>
#include <vector>

#include "bixels/image.hpp"
#include "bixels/patch.hpp"

namespace bixels {

// The tile holding a (clamped) point and the point's local coordinates in it.
struct TilePoint {
    int tx = 0, ty = 0;
    double dx = 0, dy = 0;
};
// One axis of locate(): the clamped coordinate split into cell index and fraction. With a
// single sample on this axis there is no cell: index 0, fraction 0.
inline void locate_axis(double p, int size, int& cell, double& frac) {
    if (size < 2) {
        cell = 0;
        frac = 0.0;
        return;
    }
    const double top = double(size - 1);
    p = p < 0.0 ? 0.0 : (p > top ? top : p);
    cell = int(p) < size - 2 ? int(p) : size - 2;
    frac = p - cell;
}

// Requires finite coordinates.
TilePoint locate(const Image& img, double px, double py);

// The boundary-free bilinear value at t into out[0 .. channels) (float or double): the one
// bilinear kernel of evaluation and warps. A sample of weight zero is not read, so that a
// NaN or infinite neighbour (0 * inf is NaN) cannot reach a point on a sample or tile side.
template <class T>
void bilinear_at(const Image& img, const TilePoint& t, T* out) {
    const int C = img.channels();
    const int x1 = t.tx + 1 < img.width() ? t.tx + 1 : t.tx, y1 = t.ty + 1 < img.height() ? t.ty + 1 : t.ty;
    const float* a = img.sample(t.tx, t.ty);
    const float* b = img.sample(x1, t.ty);
    const float* c = img.sample(x1, y1);
    const float* d = img.sample(t.tx, y1);
    const double wa = (1 - t.dx) * (1 - t.dy), wb = t.dx * (1 - t.dy), wc = t.dx * t.dy, wd = (1 - t.dx) * t.dy;
    auto term = [](double w, float s) { return w != 0.0 ? w * s : 0.0; };
    for (int ch = 0; ch < C; ++ch)
        out[ch] = T(term(wa, a[ch]) + term(wb, b[ch]) + term(wc, c[ch]) + term(wd, d[ch]));
}

// Value at (px, py) into out[0 .. channels). Allocation-free.
void evaluate(const Image& img, double px, double py, float* out);

// Values at n points (x0, y0, x1, y1, ...) into out (n x channels). Large batches run on
// `threads` threads (0: all cores).
void evaluate(const Image& img, const double* points, std::size_t n, float* out, int threads = 0);
std::vector<float> evaluate(const Image& img, const std::vector<double>& points, int threads = 0);

// The same image with every side intact: plain bilinear interpolation of the samples.
void evaluate_bilinear(const Image& img, double px, double py, float* out);

// The patch of the region holding (px, py): what evaluate uses there. Also gives the tile.
TilePoint patch_at(const Image& img, double px, double py, PatchMatrix& out, Region* region = nullptr);

}  // namespace bixels
