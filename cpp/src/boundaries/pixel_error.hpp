// What boundary detection and refinement know of the pixels' errors: their noise, the error
// lossy compression adds near steps, and how far RGB chroma is to be trusted against luma,
// with the working colour basis that weighs chroma by it (JPEG's 4:2:0 chroma, subsampled
// and coarsely quantised, would otherwise pass its block steps for boundaries and pull
// edges off their luma).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace bixels::pixel_error {

inline constexpr double kQuantisation = 0.5 / 255.0;  // errors below an 8-bit level's are no errors

// Row-major pixels, read clamped to the edge.
class Pixels {
public:
    Pixels(const float* data, int w, int h, int c) : data_(data), w_(w), h_(h), c_(c) {}
    int width() const { return w_; }
    int height() const { return h_; }
    int channels() const { return c_; }
    const float* data() const { return data_; }
    // Clamped to the edge.
    const float* at(int x, int y) const {
        x = std::clamp(x, 0, w_ - 1);
        y = std::clamp(y, 0, h_ - 1);
        return data_ + (std::size_t(y) * w_ + x) * c_;
    }

private:
    const float* data_;
    int w_, h_, c_;
};

// Colours as the detector weighs them: for RGB, luma (the direction of Rec. 601's weights)
// and the two directions across it (an orthonormal rotation), the latter scaled by
// sqrt(chroma_weight) so that least squares trust them less (JPEG's chroma, subsampled and
// coarsely quantised, is blurred over pixels where its luma is sharp); other channel counts
// as they are.
class ColourBasis {
public:
    // Active (pixels weighed) for RGB with chroma_weight below 1; the rotation is set up for
    // any RGB, to measure in it.
    ColourBasis(int channels, double chroma_weight)
        : active_(channels == 3 && chroma_weight < 1.0), chroma_scale_(std::sqrt(chroma_weight)) {
        if (channels != 3) return;
        const double luma[3] = {0.299, 0.587, 0.114};
        const double n = std::sqrt(luma[0] * luma[0] + luma[1] * luma[1] + luma[2] * luma[2]);
        double e1[3], e2[3] = {1.0, -1.0, 0.0}, e3[3];
        for (int c = 0; c < 3; ++c) e1[c] = luma[c] / n;
        const double along = e2[0] * e1[0] + e2[1] * e1[1] + e2[2] * e1[2];
        for (int c = 0; c < 3; ++c) e2[c] -= along * e1[c];
        const double n2 = std::sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
        for (int c = 0; c < 3; ++c) e2[c] /= n2;
        e3[0] = e1[1] * e2[2] - e1[2] * e2[1];
        e3[1] = e1[2] * e2[0] - e1[0] * e2[2];
        e3[2] = e1[0] * e2[1] - e1[1] * e2[0];
        for (int c = 0; c < 3; ++c) rotation_[0][c] = e1[c], rotation_[1][c] = e2[c], rotation_[2][c] = e3[c];
    }
    bool active() const { return active_; }
    double chroma_scale() const { return chroma_scale_; }
    // RGB rotated to luma and chroma, unweighed.
    void rotate(const float* rgb, float* out) const {
        for (int k = 0; k < 3; ++k)
            out[k] = float(rotation_[k][0] * rgb[0] + rotation_[k][1] * rgb[1] + rotation_[k][2] * rgb[2]);
    }
    // The largest channel difference of two working colours, in the input's channels (back
    // by the transpose) but with their chroma difference still weighed: a step JPEG's chroma
    // blocks make alone is no boundary. (Of doubles, or of floats: pixels as they are.)
    template <class T>
    double step(const T* a, const T* b, int channels) const {
        double largest = 0;
        if (!active_) {
            for (int c = 0; c < channels; ++c) largest = std::max(largest, std::abs(double(b[c]) - double(a[c])));
            return largest;
        }
        for (int c = 0; c < 3; ++c) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += rotation_[k][c] * (double(b[k]) - double(a[k]));
            largest = std::max(largest, std::abs(d));
        }
        return largest;
    }

private:
    bool active_;
    double chroma_scale_;
    double rotation_[3][3] = {};
};

// The noise deviation from each pixel's RMS misfit of its 3 x 3 least-squares plane
// (plane_rms, over `channels` channels pooled).
double estimate_noise(const std::vector<float>& rms_of_planes, int channels);
// Each pixel's RMS misfit of its 3 x 3 least-squares plane, over channels [c0, c1).
std::vector<float> plane_rms(const Pixels& px, int c0, int c1, int threads);
// Each pixel's error (a standard deviation) that lossy compression adds near strong steps,
// from the plane misfits (plane_rms over all channels) beyond the noise: a share of the
// step nearby (the largest channel range over the 7 x 7 block around the pixel). 0 for
// clean and for noisy pixels. Unlike noise, it is alike in neighbouring pixels, so fitting
// more of them does not average it away. `contrast` is the least step that counts.
std::vector<float> compression_error(const Pixels& px, const std::vector<float>& rms, double noise, double contrast,
                                     int threads);
// How far RGB chroma is to be trusted against luma, in (0, 1], from the pixels rotated to
// luma and chroma (ColourBasis::rotate): about 1 for clean and for noisy pixels, far below
// for JPEG's chroma. `contrast` is the least step that counts.
double chroma_weight(const Pixels& rotated, double contrast, int threads);

// Where boundaries are placed (a block's coverages in detection, refinement's fits), lossy
// chroma weighs this much less again: JPEG's 4:2:0 chroma is blurred over two pixels, and a
// blur draws curved edges in (discs of radius 4 came out 0.16 px small).
inline constexpr double kPositionChroma = 0.1;

// The pixels in the working colour basis: RGB whose chroma_weight is well below 1 converted
// (ColourBasis), anything else as given.
class WeighedPixels {
public:
    // for_positions: lossy chroma weighed down by kPositionChroma more.
    WeighedPixels(const float* pixels, int width, int height, int channels, double contrast, int threads,
                  bool for_positions = false);
    const Pixels& pixels() const { return pixels_; }
    const ColourBasis& basis() const { return basis_; }
    // pixels() may point into this object.
    WeighedPixels(const WeighedPixels&) = delete;
    WeighedPixels& operator=(const WeighedPixels&) = delete;

private:
    ColourBasis basis_;
    std::vector<float> working_;
    Pixels pixels_;
};

}  // namespace bixels::pixel_error
