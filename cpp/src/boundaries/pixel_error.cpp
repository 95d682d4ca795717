#include "boundaries/pixel_error.hpp"

#include "bixels/parallel.hpp"

namespace bixels::pixel_error {

namespace {

constexpr double kTrustChroma = 0.8;           // a chroma weight this high is taken as 1
// And never below this: JPEG's chroma is blurred over a pixel or two and blocky, but a
// strong chroma step (yellow on grey) is still an edge.
constexpr double kLeastChromaWeight = 0.1;
constexpr int kErrorReach = 3;                 // compression error is judged by the 7 x 7 block's range

// The colours' departure from a two-colour mixture across steps: at each pixel whose 3 x 3
// block spans a step of at least `strong` (in luma or chroma), the RMS distance (14 degrees of freedom of
// 27) of the block's colours from their principal line (total least squares, so that
// noise counts alike in every direction of colour); the median. An area-sampled step
// between two colours mixes them by one coverage, so only noise and quantisation leave the
// line; JPEG's chroma, subsampled and quantised coarsely, is displaced from its luma and
// leaves it far more.
double mixture_departure(const Pixels& rotated, double strong, int threads) {
    const int W = rotated.width(), H = rotated.height();
    std::vector<float> residual(std::size_t(W) * H, -1.0f);  // -1: no step here
    parallel_for(0, std::size_t(H), threads, 8, [&](std::size_t y0, std::size_t y1) {
        for (int y = int(y0); y < int(y1); ++y)
            for (int x = 0; x < W; ++x) {
                double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, mean[3] = {0, 0, 0};
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const float* v = rotated.at(x + dx, y + dy);
                        for (int c = 0; c < 3; ++c) {
                            lo[c] = std::min(lo[c], double(v[c])), hi[c] = std::max(hi[c], double(v[c]));
                            mean[c] += v[c] / 9.0;
                        }
                    }
                if (!(std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) >= strong)) continue;
                double m[3][3] = {};  // the scatter matrix
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const float* v = rotated.at(x + dx, y + dy);
                        for (int i = 0; i < 3; ++i)
                            for (int j = 0; j < 3; ++j) m[i][j] += (v[i] - mean[i]) * (v[j] - mean[j]);
                    }
                // Its largest eigenvalue by power iteration (the step makes it dominant).
                double u[3] = {1, 0, 0}, largest = 0;
                for (int round = 0; round < 12; ++round) {
                    double next[3];
                    for (int i = 0; i < 3; ++i) next[i] = m[i][0] * u[0] + m[i][1] * u[1] + m[i][2] * u[2];
                    largest = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
                    if (!(largest > 0)) break;
                    for (int i = 0; i < 3; ++i) u[i] = next[i] / largest;
                }
                const double off_line = std::max(0.0, m[0][0] + m[1][1] + m[2][2] - largest);
                residual[std::size_t(y) * W + x] = float(std::sqrt(off_line / 14.0));
            }
    });
    std::vector<float> found;
    for (float r : residual)
        if (r >= 0 && std::isfinite(r)) found.push_back(r);
    if (found.empty()) return 0.0;
    std::nth_element(found.begin(), found.begin() + std::ptrdiff_t(found.size() / 2), found.end());
    return found[found.size() / 2];
}

}  // namespace

// The noise: the RMS misfit of the 3 x 3 planes (6 degrees of freedom of 9 per channel, of
// `channels` pooled) at the quietest quarter of the pixels, where nothing but noise departs
// from a plane; edges, however many, lie in the other three quarters.
double estimate_noise(const std::vector<float>& rms_of_planes, int channels) {
    std::vector<float> rms;
    rms.reserve(rms_of_planes.size());
    for (float v : rms_of_planes)
        if (std::isfinite(v)) rms.push_back(v);  // NaN would break the ordering
    if (rms.empty()) return 0.0;
    const std::size_t k = rms.size() / 4;
    std::nth_element(rms.begin(), rms.begin() + k, rms.end());
    // rms^2 is sigma^2 (6/9) chi^2_k / k with k = 6C, whose quarter quantile is about
    // (1 - 2/(9k) - 0.674 sqrt(2/(9k)))^3 (Wilson and Hilferty).
    const double dof = 6.0 * channels;
    const double quarter = std::pow(1.0 - 2.0 / (9.0 * dof) - 0.674 * std::sqrt(2.0 / (9.0 * dof)), 3.0);
    return double(rms[k]) / std::sqrt(quarter * 6.0 / 9.0);
}

// Each pixel's RMS misfit of its 3 x 3 least-squares plane, over channels [c0, c1).
std::vector<float> plane_rms(const Pixels& px, int c0, int c1, int threads) {
    std::vector<float> rms(std::size_t(px.width()) * px.height());
    parallel_for(0, std::size_t(px.height()), threads, 8, [&](std::size_t y0, std::size_t y1) {
        for (int y = int(y0); y < int(y1); ++y)
            for (int x = 0; x < px.width(); ++x) {
                double squares = 0;
                for (int c = c0; c < c1; ++c) {
                    double sum = 0, sx = 0, sy = 0, sq = 0;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const double v = px.at(x + dx, y + dy)[c];
                            sum += v;
                            sx += dx * v;
                            sy += dy * v;
                            sq += v * v;
                        }
                    // The residual sum of squares of a least-squares plane on the 3 x 3 grid.
                    squares += std::max(0.0, sq - sum * sum / 9.0 - (sx * sx + sy * sy) / 6.0);
                }
                rms[std::size_t(y) * px.width() + x] = float(std::sqrt(squares / (9.0 * (c1 - c0))));
            }
    });
    return rms;
}

namespace {

// Each pixel's step nearby: the largest channel range over its (2 kErrorReach + 1)^2 block
// (over columns, then over rows).
std::vector<float> step_ranges(const Pixels& px, int threads) {
    const int W = px.width(), H = px.height(), C = px.channels();
    const auto index = [W](int x, int y) { return std::size_t(y) * W + x; };
    std::vector<float> lo(std::size_t(W) * H * C), hi(lo.size()), range(std::size_t(W) * H);
    parallel_for(0, std::size_t(H), threads, 8, [&](std::size_t y0, std::size_t y1) {
        for (int y = int(y0); y < int(y1); ++y)
            for (int x = 0; x < W; ++x)
                for (int c = 0; c < C; ++c) {
                    float a = px.at(x, y - kErrorReach)[c], b = a;
                    for (int dy = -kErrorReach + 1; dy <= kErrorReach; ++dy) {
                        const float v = px.at(x, y + dy)[c];
                        a = std::min(a, v);
                        b = std::max(b, v);
                    }
                    lo[index(x, y) * C + c] = a;
                    hi[index(x, y) * C + c] = b;
                }
    });
    parallel_for(0, std::size_t(H), threads, 8, [&](std::size_t y0, std::size_t y1) {
        for (int y = int(y0); y < int(y1); ++y)
            for (int x = 0; x < W; ++x) {
                double widest = 0;
                for (int c = 0; c < C; ++c) {
                    float a = lo[index(x, y) * C + c], b = hi[index(x, y) * C + c];
                    for (int dx = -kErrorReach; dx <= kErrorReach; ++dx) {
                        const std::size_t q = index(std::clamp(x + dx, 0, W - 1), y) * C + c;
                        a = std::min(a, lo[q]);
                        b = std::max(b, hi[q]);
                    }
                    widest = std::max(widest, double(b) - a);
                }
                range[index(x, y)] = float(widest);
            }
    });
    return range;
}

// The error lossy compression adds near strong steps (JPEG's ringing and block steps; none
// in flat areas), as a share of the step nearby: the plane misfit beyond the noise over the
// step's range at the quietest quarter of the pixels near strong steps, those off the step
// itself (whose misfit is the step's).
double estimate_compression(const std::vector<float>& rms, const std::vector<float>& range, double noise,
                            double contrast) {
    const double strong = std::max(2.0 * contrast, 10.0 * noise);  // above the noise's own range
    const double noise_rms = 0.82 * noise;  // noise alone gives an RMS of about 0.82 sigma
    std::vector<float> ratio;
    for (std::size_t i = 0; i < range.size(); ++i)
        if (range[i] >= strong && std::isfinite(rms[i]))
            ratio.push_back(float(std::sqrt(std::max(0.0, double(rms[i]) * rms[i] - noise_rms * noise_rms)) / range[i]));
    if (ratio.empty()) return 0.0;
    const std::size_t k = ratio.size() / 4;
    std::nth_element(ratio.begin(), ratio.begin() + k, ratio.end());
    return ratio[k] / 0.82;
}

}  // namespace

std::vector<float> compression_error(const Pixels& px, const std::vector<float>& rms, double noise, double contrast,
                                     int threads) {
    std::vector<float> range = step_ranges(px, threads);
    const double relative = estimate_compression(rms, range, noise, contrast);
    for (float& r : range) r = float(relative * r);
    return range;
}

// The ratio of the luma's error (its noise, and an 8-bit level's quantisation) to the
// colours' departure from a two-colour mixture across steps (mixture_departure), squared,
// at most 1.
double chroma_weight(const Pixels& rotated, double contrast, int threads) {
    const double luma_noise = estimate_noise(plane_rms(rotated, 0, 1, threads), 1);
    const double luma_error = std::hypot(kQuantisation, luma_noise);
    const double departure = mixture_departure(rotated, std::max(2.0 * contrast, 10.0 * luma_noise), threads);
    return departure > 0 ? std::min(1.0, luma_error * luma_error / (departure * departure)) : 1.0;
}

WeighedPixels::WeighedPixels(const float* pixels, int width, int height, int channels, double contrast, int threads,
                             bool for_positions)
    : basis_(channels, 1.0), pixels_(pixels, width, height, channels) {
    if (channels != 3) return;
    // Rotated once: the chroma weight is measured there, and the chroma weighed in place.
    const std::size_t n = std::size_t(width) * std::size_t(height);
    working_.resize(n * 3);
    for (std::size_t i = 0; i < n; ++i) basis_.rotate(pixels + 3 * i, working_.data() + 3 * i);
    const double w = chroma_weight(Pixels(working_.data(), width, height, 3), contrast, threads);
    if (w >= kTrustChroma) {  // chroma about as trustworthy as luma (no lossy compression): the plain channels
        std::vector<float>().swap(working_);
        return;
    }
    basis_ = ColourBasis(3, std::max(w, kLeastChromaWeight));
    const float s = float(basis_.chroma_scale() * (for_positions ? std::sqrt(kPositionChroma) : 1.0));
    for (std::size_t i = 0; i < n; ++i) working_[3 * i + 1] *= s, working_[3 * i + 2] *= s;
    pixels_ = Pixels(working_.data(), width, height, channels);
}

}  // namespace bixels::pixel_error
