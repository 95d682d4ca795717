#include "bixels/detect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <tuple>

#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"
#include "bixels/output_size.hpp"
#include "bixels/parallel.hpp"
#include "boundaries/corners.hpp"
#include "boundaries/curve_through.hpp"
#include "boundaries/pixel_error.hpp"
#include "boundaries/plic.hpp"
#include "boundaries/segment_grid.hpp"
#include "boundaries/two_colour_fit.hpp"
#include "detail/union_find.hpp"

namespace bixels {

namespace {

using namespace pixel_error;

constexpr int kWindow = 2;          // regions are looked for in the 5 x 5 block around a pixel
constexpr int kColourWindow = 4;     // and their colours from the 9 x 9 block (noise and JPEG average out)
constexpr int kFarWindow = 8;        // and in the 17 x 17, where neither holds one (inside small print)
// A thin stroke's colour from farther along it (traced_colour): its core is followed up to
// kTraceSteps pixels either way while they keep kTraceFade of the first one's squared
// distance from the ground, to a pixel kTraceGain farther from it and pure (pure_core:
// the pixels across sum to kTracePure times its distance or more); taken where the stroke
// here is kTraceLeast of that colour or more (in coverage).
constexpr int kTraceSteps = 128;
constexpr double kTraceFade = 0.25, kTraceGain = 1.2, kTracePure = 2.1, kTraceLeast = 0.5;
constexpr int kMaxLabels = 8;        // regions a pixel's colours are looked for among
constexpr double kSignificantSlope = 3.0;  // a region's slope beyond this many of its standard errors is shading, not noise
constexpr double kMaxMisfit = 0.25; // a chord's 3 x 3 block misfit (RMS coverage) beyond this: not an edge
// A stroke's sides both in the 3 x 3 block, where no one line fits it: a band, taken where
// it misfits by kMaxBandMisfit or less and is at most kMaxBandWidth wide (wider strokes
// have a line of their own on each side).
constexpr double kMaxBandMisfit = 0.1;
constexpr double kMaxBandWidth = 2.0;
// A bent band fits a wide shape's corner too, its far side open: a thin stroke's, bent, is
// taken where the pixels this far (px) beyond both its sides are mostly the ground.
constexpr double kBeyondSide = 1.0;
// A thin core's colour is looked for on the way from the region's colour through the
// pixel's, within this cone (off over along), where the pixel is this far (over the
// contrast) from the region's colour; nearer, the way is not clear (where strokes are
// packed, the region's colour carried from far off may lie past the pixel's).
constexpr double kClearWay = 1.0, kWayCone = 0.5;
// Two regions' colours with a residual this many times what explains a pixel are far from
// explaining it: a stroke between them (an outline) is looked for. (JPEG's chroma errors
// pass the bound itself, and strokes found there put two-colour edges off.)
constexpr double kFarFromExplained = 4.0;
// A third colour is told from a mixture of two where the sine of the angle between its
// way and theirs from the first, squared, is at least this (30 degrees).
constexpr double kThirdColourApart = 0.25;
// A step between pure pixels is put on the pixel side between them where a pure pixel's
// margin for noise (in coverage) is at most this: within it of the truth, the step enlarges
// sharper than the gap left without it (along an edge near a pixel row, in noise of 0.03).
constexpr double kSideMargin = 0.15;
constexpr double kCornerReach = 2.0;  // pixels this near a corner put back tell whether it is one
constexpr int kMinWindow = 6;         // and no fewer tell it
// A vertex (place_vertices) is looked for from this many steps of kCornerStep behind where
// the chords put it to this many on.
constexpr int kVertexStepsBack = 5, kVertexSteps = 10;
constexpr double kVertexGain = 0.8;     // where the pixels take its new place this much better
constexpr double kFarVertexGain = 0.25;  // and this much, where that moves it off its old segments
constexpr int kVertexOvershoot = 2;     // steps past its neighbours' lines' crossing, at most
constexpr int kJoinArm = 2;           // nodes of each arm a join is judged with
constexpr double kOnChain = 0.1;      // px: a boundary this near a chain (continued) all along is the chain's own
// RMS residual over contrast: two flat colours either side of a boundary put where no
// chord shows it (a tip beyond a cut, a corner across a gap) explain the pixels this well
// (a needle's true tip 0.02, a letter's corner 0.05; a spike put through a stem into the
// ground beyond 0.9).
constexpr double kShapeMisfit = 0.1;
// A join of dangling ends through a corner more than another explains the pixels this
// many times better (best_join).
constexpr double kSimplerGain = 0.8;
constexpr double kMaxJudgedTurn = 2.2;  // radians: corners turning more are not judged (see chain)
constexpr double kCornerStep = 0.1;     // px: the grid a corner is placed on, around its arms' crossing
constexpr int kCornerSteps = 3;         // steps each way
constexpr double kCapCosine = 0.94;     // a stroke's sides run on within 20 degrees of each other to its end
constexpr double kMinCapWidth = 0.5;    // and end at least this far apart
constexpr double kCapError = 2.0 / 255;  // in pixels whose error is at most this (two 8-bit levels)
// A stub off a straight side (square_stubs): at most kMaxStub along it, its points off the
// line by kStubMinDepth or more, back on it within kStubOnLine.
constexpr double kMaxStub = 4.0, kStubMinDepth = 0.4, kStubOnLine = 0.25, kStubStep = 0.25;
constexpr int kCapStepsBack = 5, kCapSteps = 20;  // a cap is placed from half a pixel behind the farther end to 2 px on
constexpr double kJoinRadius = 0.5;  // chord ends of neighbouring pixels this close meet
constexpr double kGapRadius = 1.5;    // dangling ends this close may be joined across a corner
// Ends left dangling by every other join, this close, are joined where their last chords
// cross within kLastChordReach of both (the bar of a small "e" ends 1.5 px short of its
// eye, where a curve meets it). Only then: before, they took ends from straight arms that
// cross farther on, at a truer corner.
constexpr double kLooseGapRadius = 2.0, kLastChordReach = 1.5;
// px on along a last chord a corner across such a gap may lie, on a grid of this step
constexpr double kGapCornerReach = 2.0, kGapCornerStep = 0.2;
constexpr double kArmGapRadius = 3.0; // and this close, at the crossing of straight arms
constexpr double kTeeReach = 2.0;     // a dangling end this near another line, ahead, ends on it
constexpr double kTeeSine = 0.5;      // and crosses it at 30 degrees or more
constexpr double kMinArm = 3.0;       // if its arm is this long (shorter: noise, left alone)
constexpr int kMaxPalette = 256;      // regions beyond this: no palette look-up for thin ones
// A chord's curvature, from those around it (bend_chords): they run along it within 45
// degrees, reach a sample or more to either side, and lie on a parabola within 0.15 px RMS;
// radii under 1.5 px are taken as 1.5.
constexpr double kAlongCosine = 0.7;
constexpr double kMinReach = 1.0;
constexpr double kMaxBendMisfit = 0.15;
constexpr double kMaxCurvature = 1.0 / 1.5;

double dist(Point p, Point q) { return std::hypot(p.x - q.x, p.y - q.y); }

// Whether colour q lies on the way from colour `from` towards colour `to`: ahead of
// `from`, within kWayCone (off it over along it).
template <class Q, class T>
bool on_the_way(const Q* q, const double* from, const T* to, int channels) {
    double along = 0, q2 = 0, t2 = 0;
    for (int c = 0; c < channels; ++c) {
        const double dq = q[c] - from[c], dt = to[c] - from[c];
        along += dq * dt, q2 += dq * dq, t2 += dt * dt;
    }
    if (!(t2 > 0) || !(along > 0)) return false;
    along *= along / t2;  // squared, along the way
    return q2 - along <= kWayCone * kWayCone * along;
}

// The neighbour of `node` that is not `prev` (its first, from an end: prev -1).
int node_after(const std::vector<std::vector<int>>& next, int prev, int node) {
    const std::vector<int>& around = next[std::size_t(node)];
    return around[0] == prev ? around.back() : around[0];
}

// On along an arm from `node`, reached from `prev` (-1: `node` is the arm's end), to the
// node after it; false at a junction or an end.
bool step_along(const std::vector<std::vector<int>>& next, int& prev, int& node) {
    const std::size_t degree = next[std::size_t(node)].size();
    if (prev >= 0 ? degree != 2 : degree != 1) return false;
    const int following = node_after(next, prev, node);
    prev = node, node = following;
    return true;
}

struct Chord {
    int x, y;  // the pixel
    Point a, b;
};

// A pixel of one region beside a step to another, with no mixture of the two to place a
// boundary by: its region, the other, and the other's share in it (at most the noise's
// margin). Two such pixels side by side, each the other's region, have their boundary on
// the pixel side between them (aliased drawing, stems snapped to the pixel grid).
struct Pure {
    int self = -1, other = -1;
    double share = 0;
};
// The label a thin stroke's core stands under in Pure (it has no region of its own).
constexpr int kCoreLabel = -2;

// A chord's line fitted in noise, with what it was fitted to: fitted again, bent as the
// chords around it bend (bend_chords), it no longer cuts curves short.
struct NoisyFit {
    int chord;  // in find_chords' list
    plic::Line line;
    double raw[9];  // the block's coverages, unclipped
    double noise;   // in coverage
};

// Each pixel's chords, [begin(q), end(q)) of a list where a pixel's chords follow each other.
struct ChordsAt {
    std::vector<int> first;
    std::vector<std::uint8_t> count;
    ChordsAt(const std::vector<Chord>& chords, int width, int height)
        : first(std::size_t(width) * height, 0), count(first.size(), 0) {
        for (std::size_t i = chords.size(); i-- > 0;) {
            const std::size_t q = std::size_t(chords[i].y) * width + chords[i].x;
            first[q] = int(i);
            ++count[q];
        }
    }
    int begin(std::size_t q) const { return first[q]; }
    int end(std::size_t q) const { return first[q] + count[q]; }
};

// Solves m x = r (Cramer's rule); false when m is singular.
bool solve3(const double m[3][3], const double r[3], double x[3]) {
    const auto det = [](const double a[3][3]) {
        return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double d = det(m);
    if (!(std::abs(d) > 1e-12)) return false;
    for (int k = 0; k < 3; ++k) {
        double a[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) a[i][j] = j == k ? r[i] : m[i][j];
        x[k] = det(a) / d;
    }
    return true;
}

class Detector {
public:
    Detector(const Pixels& px, const ColourBasis& basis, const DetectOptions& opt) : px_(px), basis_(basis), opt_(opt) {
        const std::size_t n = std::size_t(px.width()) * px.height();
        plane_.assign(n * px.channels() * 3, 0.0f);
        misfit_.assign(n, 0.0f);
        slope_.assign(n, 0.0f);
        rms_.assign(n, 0.0f);
        sigma_.assign(n, 0.0f);
        smooth_.assign(n, 0);
        label_.assign(n, -1);
    }

    void run(Detected& out) {
        fit_planes();
        out.report.noise = noise_ = estimate_noise(rms_, px_.channels());
        estimate_local_error();
        // Smooth: the block on its plane within the pixel's error, in the largest misfit
        // and, more tightly, in the RMS (noise alone gives an RMS of about 0.82 sigma); and
        // gently sloped: a plane fits the ramp a straight edge makes of a 3 x 3 block well,
        // but with the slope of the edge's step (the noise of a fitted slope is sigma /
        // sqrt(6)).
        for (std::size_t i = 0; i < smooth_.size(); ++i) {
            const double smooth_limit = std::max(3.0 / 255.0, 6.0 * sigma_[i]);
            const double rms_limit = std::max(1.5 / 255.0, 1.6 * sigma_[i]);
            const double slope_limit = 0.5 * opt_.contrast + 3.0 * sigma_[i] / std::sqrt(6.0);
            smooth_[i] = misfit_[i] <= smooth_limit && rms_[i] <= rms_limit && slope_[i] <= slope_limit;
        }
        out.report.regions = find_regions();
        make_palette();
        std::vector<NoisyFit> fits;
        std::vector<Chord> chords = find_chords(fits);
        bend_chords(chords, fits);
        out.report.edge_pixels = int(chords.size());
        chain(chords, out);
    }

private:
    std::size_t index(int x, int y) const { return std::size_t(y) * px_.width() + x; }
    // Whether the pixel under p errs by no more than `error` (by default kCapError: 8-bit
    // quantisation, no noise nor compression).
    bool clean(Point p, double error = kCapError) const {
        const int x = std::clamp(int(std::lround(p.x)), 0, px_.width() - 1);
        const int y = std::clamp(int(std::lround(p.y)), 0, px_.height() - 1);
        return sigma_[index(x, y)] <= error;
    }

    // Each pixel's error (standard deviation): the noise, and the error that lossy
    // compression adds near strong steps.
    void estimate_local_error() {
        const std::vector<float> compression = compression_error(px_, rms_, noise_, opt_.contrast, opt_.threads);
        for (std::size_t i = 0; i < sigma_.size(); ++i) sigma_[i] = float(std::hypot(noise_, compression[i]));
    }

    // Each pixel's least-squares plane over its 3 x 3 block, per channel (value, d/dx,
    // d/dy), its largest misfit, its RMS misfit and its steepest slope.
    void fit_planes() {
        const int C = px_.channels();
        parallel_for(0, std::size_t(px_.height()), opt_.threads, 8, [&](std::size_t y0, std::size_t y1) {
            for (int y = int(y0); y < int(y1); ++y)
                for (int x = 0; x < px_.width(); ++x) {
                    float* plane = plane_.data() + index(x, y) * C * 3;
                    double worst = 0.0, squares = 0.0, steepest = 0.0;
                    for (int c = 0; c < C; ++c) {
                        double sum = 0, sx = 0, sy = 0;
                        for (int dy = -1; dy <= 1; ++dy)
                            for (int dx = -1; dx <= 1; ++dx) {
                                const double v = px_.at(x + dx, y + dy)[c];
                                sum += v;
                                sx += dx * v;
                                sy += dy * v;
                            }
                        const double a = sum / 9.0, bx = sx / 6.0, by = sy / 6.0;
                        for (int dy = -1; dy <= 1; ++dy)
                            for (int dx = -1; dx <= 1; ++dx) {
                                const double r = px_.at(x + dx, y + dy)[c] - (a + bx * dx + by * dy);
                                worst = std::max(worst, std::abs(r));
                                squares += r * r;
                            }
                        steepest = std::max({steepest, std::abs(bx), std::abs(by)});
                        plane[c * 3] = float(a);
                        plane[c * 3 + 1] = float(bx);
                        plane[c * 3 + 2] = float(by);
                    }
                    misfit_[index(x, y)] = float(worst);
                    slope_[index(x, y)] = float(steepest);
                    rms_[index(x, y)] = float(std::sqrt(squares / (9.0 * C)));
                }
        });
    }

    // Connected smooth pixels of one colour; regions of at least min_region pixels get labels.
    int find_regions() {
        const int W = px_.width(), H = px_.height();
        UnionFind uf(std::size_t(W) * H);
        // Neighbours join when their planes agree: the plane of one, carried one pixel on,
        // meets the other's value within a quarter of the contrast and the noise of a mean
        // of nine.
        const int C = px_.channels();
        const auto agree = [&](std::size_t p, std::size_t q, int along) {
            const double join = std::max(0.25 * opt_.contrast, 2.0 * std::max(sigma_[p], sigma_[q]));
            const float *a = plane_.data() + p * C * 3, *b = plane_.data() + q * C * 3;
            for (int c = 0; c < C; ++c)
                if (std::abs(b[c * 3] - (a[c * 3] + a[c * 3 + along])) > join) return false;
            return true;
        };
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (!smooth_[index(x, y)]) continue;
                if (x + 1 < W && smooth_[index(x + 1, y)] && agree(index(x, y), index(x + 1, y), 1))
                    uf.join(index(x, y), index(x + 1, y));
                if (y + 1 < H && smooth_[index(x, y + 1)] && agree(index(x, y), index(x, y + 1), 2))
                    uf.join(index(x, y), index(x, y + 1));
            }
        std::vector<int> size(std::size_t(W) * H, 0);
        for (std::size_t i = 0; i < size.size(); ++i)
            if (smooth_[i]) ++size[uf.find(i)];
        std::vector<int> label_of_root(size.size(), -1);
        int& regions = regions_;
        for (std::size_t i = 0; i < size.size(); ++i) {
            if (!smooth_[i]) continue;
            const std::size_t r = uf.find(i);
            if (size[r] < opt_.min_region) continue;
            if (label_of_root[r] < 0) label_of_root[r] = regions++;
            label_[i] = label_of_root[r];
        }
        // Inner pixels: their whole 3 x 3 block is of their region. A smooth pixel next to
        // a pixel nearly pure (an edge near a pixel side) has that pixel's bit of the other
        // colour in its plane, which carried on to the edge is that much off.
        inner_.assign(label_.size(), 0);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int l = label_[index(x, y)];
                bool inner = l >= 0;
                for (int dy = -1; dy <= 1 && inner; ++dy)
                    for (int dx = -1; dx <= 1 && inner; ++dx) {
                        const int qx = x + dx, qy = y + dy;
                        if (qx >= 0 && qy >= 0 && qx < W && qy < H) inner = label_[index(qx, qy)] == l;
                    }
                inner_[index(x, y)] = inner;
            }
        return regions;
    }

    // Each region's mean colour: the colour of a region too thin for smooth pixels of its
    // own nearby (a stroke, a thin line) is looked for here.
    void make_palette() {
        const int C = px_.channels();
        palette_.assign(std::size_t(regions_) * C, 0.0);
        std::vector<int> count(std::size_t(regions_), 0);
        for (std::size_t i = 0; i < label_.size(); ++i) {
            if (label_[i] < 0) continue;
            const float* v = px_.at(int(i % px_.width()), int(i / px_.width()));
            for (int c = 0; c < C; ++c) palette_[std::size_t(label_[i]) * C + c] += v[c];
            ++count[std::size_t(label_[i])];
        }
        for (int r = 0; r < regions_; ++r)
            for (int c = 0; c < C; ++c) palette_[std::size_t(r) * C + c] /= count[std::size_t(r)];
        // A region whose colour varies (a gradient) has no one colour to stand in for it:
        // uniform regions vary by little more than the noise (RMS over the channels).
        std::vector<double> spread(std::size_t(regions_), 0.0), error(std::size_t(regions_), 0.0);
        for (std::size_t i = 0; i < label_.size(); ++i) {
            if (label_[i] < 0) continue;
            error[std::size_t(label_[i])] += double(sigma_[i]) * sigma_[i];
            const float* v = px_.at(int(i % px_.width()), int(i / px_.width()));
            const double* mean = palette_.data() + std::size_t(label_[i]) * C;
            for (int c = 0; c < C; ++c) spread[std::size_t(label_[i])] += (v[c] - mean[c]) * (v[c] - mean[c]);
        }
        uniform_.assign(std::size_t(regions_), 0);
        for (int r = 0; r < regions_; ++r) {
            const double n = count[std::size_t(r)];
            const double limit = std::max(0.1 * opt_.contrast, 1.5 * std::sqrt(error[std::size_t(r)] / n));
            uniform_[std::size_t(r)] = std::sqrt(spread[std::size_t(r)] / (n * C)) <= limit;
        }
    }

    // The colour region `label` has at (x, y): its smooth pixels within `reach` (4: the 9 x 9 block), each
    // carried on to (x, y), averaged (over the 5 x 5 block, JPEG 80 edges were placed 10%
    // worse, and edges in noise 0.03 15%). Inner pixels are carried on by their planes, the
    // others (their planes hold a bit of a neighbour region) from their own values by the
    // inner pixels' slope. False when none is there.
    bool local_colour(int x, int y, int label, double* colour, int reach) const {
        const int C = px_.channels();
        std::fill(colour, colour + C, 0.0);
        // The slope of the region here, its inner pixels' (with none, each pixel's own plane
        // carries it on).
        thread_local std::vector<double> slope;  // d/dx, d/dy per channel
        slope.assign(2 * std::size_t(C), 0.0);
        int inner = 0;
        for (int dy = -reach; dy <= reach; ++dy)
            for (int dx = -reach; dx <= reach; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                if (label_[index(qx, qy)] != label || !inner_[index(qx, qy)]) continue;
                const float* plane = plane_.data() + index(qx, qy) * C * 3;
                for (std::size_t c = 0; c < std::size_t(C); ++c)
                    slope[2 * c] += plane[c * 3 + 1], slope[2 * c + 1] += plane[c * 3 + 2];
                ++inner;
            }
        // A slope within its noise is taken as none: carried a few pixels on, it adds noise
        // (in JPEG 80 edges were placed 5% worse).
        const double slope_noise = sigma_[index(x, y)] / std::sqrt(6.0 * std::max(inner, 1));
        for (double& d : slope) {
            d /= std::max(inner, 1);
            if (std::abs(d) <= kSignificantSlope * slope_noise) d = 0;
        }
        int n = 0;
        for (int dy = -reach; dy <= reach; ++dy)
            for (int dx = -reach; dx <= reach; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                if (label_[index(qx, qy)] != label) continue;
                const float* plane = plane_.data() + index(qx, qy) * C * 3;
                const float* own = px_.at(qx, qy);
                for (int c = 0; c < C; ++c)
                    colour[c] += inner_[index(qx, qy)] || !inner
                                     ? plane[c * 3] - plane[c * 3 + 1] * dx - plane[c * 3 + 2] * dy
                                     : own[c] - slope[2 * std::size_t(c)] * dx - slope[2 * std::size_t(c) + 1] * dy;
                ++n;
            }
        if (!n) return false;
        for (int c = 0; c < C; ++c) colour[c] /= n;
        return true;
    }

    // The colour of a thin region's core, from the pixel nearby farthest from colours[0, C)
    // (at colours[first], replaced where it can be bettered): the mean of the unlabelled
    // pixels of the 5 x 5 block inside the region, more than half of its colour, with their
    // four neighbours too. Where none is there (a thin line, a dot) the farthest stays; in
    // noise and JPEG it overshoots (discs of radius 3 came out 0.2 px small).
    void core_colour(int x, int y, std::vector<double>& colours, std::size_t first) const {
        const int C = px_.channels();
        double d2 = 0;
        for (int c = 0; c < C; ++c) d2 += (colours[first + c] - colours[c]) * (colours[first + c] - colours[c]);
        if (!(d2 > 0)) return;
        // Another region's colour nearby, off that way, is a third colour: its pixels beside
        // the core (the far side of an outline) are more than half the core's colour too,
        // and were taken for it (an outlined disc lost 18% of its sides). Only where chroma
        // is trusted: JPEG's blurred chroma moves pixels beside an edge off the way.
        bool third = false;
        for (std::size_t k = C; k < first && !third && !basis_.active(); k += C)
            third = basis_.step(colours.data(), colours.data() + k, C) >= opt_.contrast &&
                    !on_the_way(colours.data() + k, colours.data(), colours.data() + first, C);
        // More than half the core's colour, and unlabelled; beside a third colour, on the way
        // to the core too. (Pointers into colours are taken afresh: it grows below.)
        const auto mostly = [&](int qx, int qy) {
            if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height() || label_[index(qx, qy)] >= 0) return false;
            const float* q = px_.at(qx, qy);
            double along = 0;
            for (int c = 0; c < C; ++c) along += (q[c] - colours[c]) * (colours[first + c] - colours[c]);
            return along > 0.5 * d2 && (!third || on_the_way(q, colours.data(), colours.data() + first, C));
        };
        const std::size_t sum = colours.size();
        colours.resize(sum + C, 0.0);
        int n = 0;
        for (int dy = -kWindow; dy <= kWindow; ++dy)
            for (int dx = -kWindow; dx <= kWindow; ++dx) {
                const int qx = x + dx, qy = y + dy;
                bool inside = mostly(qx, qy);
                for (int k = 1; k < 9 && inside; k += 2) inside = mostly(qx + k % 3 - 1, qy + k / 3 - 1);
                if (!inside) continue;
                const float* q = px_.at(qx, qy);
                for (int c = 0; c < C; ++c) colours[sum + c] += q[c];
                ++n;
            }
        if (n >= 2)
            for (int c = 0; c < C; ++c) colours[first + c] = colours[sum + c] / n;
        colours.resize(sum);
    }

    // The colour of a stroke too thin for smooth pixels of its own nearby, from farther
    // along it where it is wider (the thin end of a wedge, a hairline leaving a blot): its
    // most covered pixel here holds ground too (a wedge's end under a pixel wide came out
    // 0.4 px too wide). Its core is followed, from the pixel of the 3 x 3 block farthest
    // from `ground`, along the 5 x 5 block's long axis, both ways for up to kTraceSteps
    // pixels: to its first labelled pixel, whose region's colour it takes (label); else to
    // its first pure pixel (pure_core), the nearest along it of its own colour, which
    // shades (label kCoreLabel). False where it fades out or meets the ground first, or is
    // as thin all along (its colour cannot be told from its width then), or covers less than
    // kTraceLeast here (thinner, its two sides in one pixel crossed).
    bool traced_colour(int x, int y, const double* ground, int ground_label, double* colour, int& label) const {
        const int C = px_.channels(), W = px_.width(), H = px_.height();
        const auto off = [&](int qx, int qy) {  // squared distance from the ground
            const float* q = px_.at(qx, qy);
            double d = 0;
            for (int c = 0; c < C; ++c) d += (q[c] - ground[c]) * (q[c] - ground[c]);
            return d;
        };
        int sx = x, sy = y;
        double start = -1;
        for (int qy = std::max(y - 1, 0); qy <= std::min(y + 1, H - 1); ++qy)
            for (int qx = std::max(x - 1, 0); qx <= std::min(x + 1, W - 1); ++qx)
                if (const double o = off(qx, qy); o > start) start = o, sx = qx, sy = qy;
        // The long axis of the block's positions weighed by their distance from the ground.
        double sw = 0, mx = 0, my = 0, sxx = 0, sxy = 0, syy = 0;
        for (int dy = -kWindow; dy <= kWindow; ++dy)
            for (int dx = -kWindow; dx <= kWindow; ++dx) {
                if (sx + dx < 0 || sy + dy < 0 || sx + dx >= W || sy + dy >= H) continue;
                const double w = off(sx + dx, sy + dy);
                sw += w, mx += w * dx, my += w * dy, sxx += w * dx * dx, sxy += w * dx * dy, syy += w * dy * dy;
            }
        if (!(sw > 0 && start > 0)) return false;
        mx /= sw, my /= sw;
        const double axis = 0.5 * std::atan2(2 * (sxy / sw - mx * my), sxx / sw - mx * mx - (syy / sw - my * my));
        static constexpr int kSteps[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
        double widest = 0;  // the farther from the ground of the pure pixels either way
        for (const double sense : {1.0, -1.0}) {
            double ux = sense * std::cos(axis), uy = sense * std::sin(axis);
            int px = sx, py = sy;
            for (int step = 0; step < kTraceSteps; ++step) {
                // On to the farthest from the ground of the three pixels ahead.
                const int k = int(std::lround(std::atan2(uy, ux) / (std::acos(-1.0) / 4)));
                int bx = -1, by = -1;
                double best = -1;
                for (int j = k - 1; j <= k + 1; ++j) {
                    const int* d = kSteps[(j % 8 + 8) % 8];
                    const int qx = px + d[0], qy = py + d[1];
                    if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;
                    const double o = off(qx, qy);
                    if (o > best) best = o, bx = qx, by = qy;
                }
                if (best < kTraceFade * start) break;  // out of bounds, or the stroke fades out
                const int l_here = label_[index(bx, by)];
                if (l_here == ground_label) break;
                if (l_here >= 0 && local_colour(bx, by, l_here, colour, kWindow)) {
                    label = l_here;
                    return true;
                }
                if (best >= kTraceGain * start && pure_core(bx, by, std::abs(ux) >= std::abs(uy))) {
                    if (best > widest) {
                        widest = best;
                        const float* q = px_.at(bx, by);
                        std::copy(q, q + C, colour);
                    }
                    break;
                }
                const double lx = bx - px, ly = by - py, l = std::hypot(lx, ly);
                ux = 0.7 * ux + 0.3 * lx / l, uy = 0.7 * uy + 0.3 * ly / l;  // it may bend
                const double lu = std::hypot(ux, uy);
                ux /= lu, uy /= lu;
                px = bx, py = by;
            }
        }
        label = kCoreLabel;
        return widest > 0 && start >= kTraceLeast * kTraceLeast * widest;
    }

    // Whether a stroke's core pixel (x, y) is pure: across the stroke (down its column where
    // it runs nearer horizontal, else along its row), against the ground 3 pixels either
    // side (alike, within half the contrast), the pixels' distances from it sum to
    // kTracePure times its own or more, so the stroke is more than 2 px across there and
    // covers it whole (under 2 px, the sum is at most twice the most covered pixel's).
    bool pure_core(int x, int y, bool horizontal) const {
        const int C = px_.channels(), W = px_.width(), H = px_.height();
        const auto at = [&](int k) { return horizontal ? px_.at(x, y + k) : px_.at(x + k, y); };
        if (horizontal ? y < 3 || y + 3 >= H : x < 3 || x + 3 >= W) return false;
        const float *e0 = at(-3), *e1 = at(3);
        for (int c = 0; c < C; ++c)
            if (std::abs(e0[c] - e1[c]) > 0.5 * opt_.contrast) return false;
        const auto from_ground = [&](const float* v) {
            double d = 0;
            for (int c = 0; c < C; ++c) {
                const double g = 0.5 * (e0[c] + e1[c]);
                d += (v[c] - g) * (v[c] - g);
            }
            return std::sqrt(d);
        };
        double sum = 0;
        for (int k = -2; k <= 2; ++k) sum += from_ground(at(k));
        return sum >= kTracePure * from_ground(at(0));
    }

    // The fraction of colour b in value v against colour a (least squares, unclipped), and
    // the squared residual. For a block's coverages (position), lossy chroma weighs less
    // again (kPositionChroma).
    double unmix(const float* v, const double* a, const double* b, double& residual, bool position = false) const {
        const bool luma_first = position && basis_.active();
        double num = 0, den = 0;
        for (int c = 0; c < px_.channels(); ++c) {
            const double w = luma_first && c > 0 ? kPositionChroma : 1.0;
            const double d = b[c] - a[c];
            num += w * (v[c] - a[c]) * d;
            den += w * d * d;
        }
        const double alpha = den > 0 ? num / den : 0.0;
        residual = 0;
        for (int c = 0; c < px_.channels(); ++c) {
            const double r = v[c] - (a[c] + alpha * (b[c] - a[c]));
            residual += r * r;
        }
        return alpha;
    }

    // Whether a pixel of region `label` (none: -1 and below) beside (x, y), across a side,
    // holds the same colour as it within their noise.
    bool same_as_beside(int x, int y, int label) const {
        if (label < 0) return false;
        const int C = px_.channels();
        const float* v = px_.at(x, y);
        constexpr int kSides[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& side : kSides) {
            const int qx = x + side[0], qy = y + side[1];
            if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height() || label_[index(qx, qy)] != label) continue;
            const float* q = px_.at(qx, qy);
            double d = 0;
            for (int c = 0; c < C; ++c) d += (v[c] - q[c]) * (v[c] - q[c]);
            const double sigma = std::max(sigma_[index(x, y)], sigma_[index(qx, qy)]);
            if (d <= 9.0 * C * sigma * sigma) return true;
        }
        return false;
    }

    // Whether a pair of colours a step apart explains a pixel with this squared residual:
    // within its error and a tenth of the step (a gradient's).
    bool explains(double residual, double sigma, double step) const {
        return residual <= 9.0 * px_.channels() * sigma * sigma + 0.01 * step * step;
    }

    // The share of colours b and c together in value v against colour a (least squares over
    // the three, in the working basis: told apart by chroma), and the squared residual; false
    // where c lies too near the line through a and b to be told from it.
    bool unmix_three(const float* v, const double* a, const double* b, const double* c3, double& share,
                     double& residual) const {
        double bb = 0, bc = 0, cc = 0, vb = 0, vc = 0;
        for (int c = 0; c < px_.channels(); ++c) {
            const double db = b[c] - a[c], dc = c3[c] - a[c], dv = v[c] - a[c];
            bb += db * db, bc += db * dc, cc += dc * dc, vb += dv * db, vc += dv * dc;
        }
        const double det = bb * cc - bc * bc;
        if (!(det > kThirdColourApart * bb * cc)) return false;
        const double beta = (vb * cc - vc * bc) / det, gamma = (vc * bb - vb * bc) / det;
        share = beta + gamma;
        residual = 0;
        for (int c = 0; c < px_.channels(); ++c) {
            const double r = v[c] - (a[c] + beta * (b[c] - a[c]) + gamma * (c3[c] - a[c]));
            residual += r * r;
        }
        return true;
    }

    // The labels within `reach` of (x, y) not yet in labels[0, n), added, up to kMaxLabels.
    void add_labels(int x, int y, int reach, int* labels, int& n) const {
        for (int dy = -reach; dy <= reach && n < kMaxLabels; ++dy)
            for (int dx = -reach; dx <= reach && n < kMaxLabels; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                const int l = label_[index(qx, qy)];
                if (l >= 0 && std::find(labels, labels + n, l) == labels + n) labels[n++] = l;
            }
    }

    // The chords of pixel (x, y), if it holds a boundary between two regions: one, or the
    // sides of a stroke through it (none, one or two of them inside the pixel). Returns
    // how many. A line fitted in noise is kept in fit (its chord, 0, else -1). colours:
    // scratch, reused from pixel to pixel.
    int pixel_chords(int x, int y, std::vector<double>& colours, Chord out[2], NoisyFit& fit, Pure& pure) const {
        fit.chord = -1;
        pure = Pure{};
        if (smooth_[index(x, y)]) return 0;
        const int C = px_.channels();
        // In the 5 x 5 block; where none is there (small print packs edges too closely for
        // smooth pixels), in the 9 x 9, then the 17 x 17 (a letter's middle); their colours
        // from as far (at least the 9 x 9).
        int labels[kMaxLabels], n = 0, found_at = kColourWindow;
        for (const int reach : {kWindow, kColourWindow, kFarWindow}) {
            if (n) break;
            found_at = std::max(reach, kColourWindow);
            add_labels(x, y, reach, labels, n);
        }
        if (n == 0) return 0;
        colours.assign(std::size_t(n) * C, 0.0);
        for (int i = 0; i < n; ++i) local_colour(x, y, labels[i], colours.data() + std::size_t(i) * C, found_at);
        const int local = n;
        // The pair explaining the pixel best (least squares residual), with a step of at
        // least the contrast, among the pairs of colours [0, local) x [j0, count).
        const float* v = px_.at(x, y);
        const double sigma = sigma_[index(x, y)];
        int best_a = -1, best_b = -1;
        double best_residual = 0, alpha = 0;
        bool explained = false;  // whether the best pair is not far from explaining the pixel
        // Whether it bettered the pair found so far.
        const auto best_pair = [&](int j0) {
            const int count = int(colours.size() / C);
            bool better = false;
            for (int i = 0; i < local; ++i)
                for (int j = std::max(j0, i + 1); j < count; ++j) {
                    const double* ca = colours.data() + std::size_t(i) * C;
                    const double* cb = colours.data() + std::size_t(j) * C;
                    const double step = basis_.step(ca, cb, C);
                    if (step < opt_.contrast) continue;
                    double residual;
                    const double a = unmix(v, ca, cb, residual);
                    if (a < -0.25 || a > 1.25) continue;
                    // A colour from elsewhere (a stroke's) must explain the pixel.
                    if (j >= local && !explains(residual, sigma, step)) continue;
                    if (best_a < 0 || residual < best_residual)
                        best_a = i, best_b = j, best_residual = residual, alpha = a,
                        explained = explains(residual / kFarFromExplained, sigma, step), better = true;
                }
            return better;
        };
        // Two regions nearby; else the one nearby (or those with no step between them: the
        // ground and a letter's counter either side of a stroke) against a region too thin
        // for smooth pixels of its own nearby (a stroke), whose colour is one of the uniform
        // regions' elsewhere, or else that of the pixel nearby farthest from it (the core of
        // a dot or a thin line). Two regions whose colours are far from explaining the pixel
        // may have a stroke between them (an outline between two colours): it is looked
        // for, and taken where it explains the pixel better.
        const bool two_regions = best_pair(1) && explained;  // else a stroke, or a region too thin for smooth pixels
        // Each colour's region (the core of a stroke has none: kCoreLabel).
        thread_local std::vector<int> colour_label;
        colour_label.assign(labels, labels + local);
        if (!two_regions) {
            // A pixel pure in the one region nearby is explained by every palette colour
            // alike, so the one it took was chance, and its pure neighbour across a step
            // took another: the step on their side was lost (the bar of a small "e" had
            // one side, and make's samples beside it blew up). Its other colour is the
            // core's nearby.
            double off = 0;
            for (int c = 0; c < C; ++c) off += (v[c] - colours[c]) * (v[c] - colours[c]);
            const bool pure_in_local =
                local == 1 && off <= std::max(9.0 * C * sigma * sigma, std::pow(0.25 * opt_.contrast, 2));
            // The regions out to kFarWindow, each's colour carried on to here: a stroke's
            // own, farther on where it is wide enough for smooth pixels (the thin end of a
            // wedge, a stroke leaving a blot), even when it shades too much for the palette.
            // Else its colour is that of its most covered pixel, which holds some ground too
            // (strokes 0.7 to 0.95 px wide came out 0.07 to 0.4 px off).
            // (Labels found in the 17 x 17 already hold all of it.)
            if (!pure_in_local && found_at < kFarWindow) {
                int all[kMaxLabels], count = local;
                std::copy(labels, labels + local, all);
                add_labels(x, y, kFarWindow, all, count);
                for (int k = local; k < count; ++k) {
                    const std::size_t at = colours.size();
                    colours.resize(at + C);
                    local_colour(x, y, all[k], colours.data() + at, kFarWindow);
                    colour_label.push_back(all[k]);
                }
            }
            if (regions_ <= kMaxPalette && !pure_in_local)
                for (int r = 0; r < regions_; ++r)
                    if (uniform_[std::size_t(r)] &&
                        std::find(colour_label.begin(), colour_label.end(), r) == colour_label.end()) {
                        colours.insert(colours.end(), palette_.begin() + std::size_t(r) * C,
                                       palette_.begin() + std::size_t(r + 1) * C);
                        colour_label.push_back(r);
                    }
            // A thin stroke's colour from farther along it; only in clean pixels (in noise, a
            // pure pixel of the stroke is not told from a mixed one by so little).
            const auto pair_with_traced = [&]() {
                if (sigma_[index(x, y)] > kCapError) return false;
                const std::size_t first = colours.size();
                colours.resize(first + C);
                int label = kCoreLabel;
                if (traced_colour(x, y, colours.data(), labels[0], colours.data() + first, label)) {
                    colour_label.push_back(label);
                    if (best_pair(int(first / C))) return true;
                    colour_label.pop_back();
                }
                colours.resize(first);
                return false;
            };
            if (!best_pair(local) && !pair_with_traced()) {
                const std::size_t first = colours.size();
                colour_label.push_back(kCoreLabel);
                // Farthest from the region's colour, on the way the pixel's own lies from it
                // where that way is clear of the pixel's error (else, or with none on it,
                // anywhere): beside an outline between two colours the far side's pixels
                // are farther, and the core took their colour (the near side was lost).
                double toward = 0;
                for (int c = 0; c < C; ++c) toward += (v[c] - colours[c]) * (v[c] - colours[c]);
                const bool clear_way =
                    std::sqrt(toward) >= kClearWay * opt_.contrast + 3.0 * sigma * std::sqrt(double(C));
                double farthest[2] = {0, 0};  // on the way, anywhere
                const float* core[2] = {nullptr, nullptr};
                for (int dy = -kWindow; dy <= kWindow; ++dy)
                    for (int dx = -kWindow; dx <= kWindow; ++dx) {
                        const int qx = x + dx, qy = y + dy;
                        if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                        if (label_[index(qx, qy)] >= 0) continue;
                        const float* q = px_.at(qx, qy);
                        double d = 0;
                        for (int c = 0; c < C; ++c) d += (q[c] - colours[c]) * (q[c] - colours[c]);
                        for (int k = 0; k < 2; ++k)
                            if (d > farthest[k] && (k == 1 || !clear_way || on_the_way(q, colours.data(), v, C)))
                                farthest[k] = d, core[k] = q;
                    }
                if (const float* q = core[0] ? core[0] : core[1]) colours.insert(colours.end(), q, q + C);
                if (colours.size() > first) {
                    core_colour(x, y, colours, first);
                    best_pair(int(first / C));
                }
            }
        }
        if (best_a < 0) return 0;
        const double* ca = colours.data() + std::size_t(best_a) * C;
        const double* cb = colours.data() + std::size_t(best_b) * C;
        double distance = 0;
        for (int c = 0; c < C; ++c) distance += (cb[c] - ca[c]) * (cb[c] - ca[c]);
        // Noise in coverage units, and the margin it asks of a fraction.
        const double tau = std::clamp(3.0 * sigma_[index(x, y)] / std::sqrt(distance), 0.02, 0.3);
        // A clean pixel the same as a pixel of either region beside it is of that region,
        // whatever the region's colour carried here says (a low-contrast stem's planes,
        // tilted by a nearly pure pixel at its side, carried its colour 5% of the contrast
        // off, and its pure pixels took chords: a spur inside it). In noise, mixtures pass
        // for the same.
        if (sigma_[index(x, y)] <= kCapError)
            for (int k = 0; k < 2; ++k)
                if (same_as_beside(x, y, colour_label[std::size_t(k ? best_b : best_a)])) alpha = k;
        if (!(alpha > tau && alpha < 1.0 - tau)) {
            // A step to a pure pixel of the other region beside it is put on the pixel side
            // between them (side_chords), within the margin of the truth: where that is small.
            if (tau <= kSideMargin) {
                const bool in_a = alpha <= tau;
                const int label_a = colour_label[std::size_t(best_a)], label_b = colour_label[std::size_t(best_b)];
                pure.self = in_a ? label_a : label_b;
                pure.other = in_a ? label_b : label_a;
                pure.share = std::clamp(in_a ? alpha : 1.0 - alpha, 0.0, tau);
            }
            return 0;
        }
        double block[9], raw[9], lo = 1, hi = 0;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                double residual;
                raw[(dy + 1) * 3 + dx + 1] = unmix(px_.at(x + dx, y + dy), ca, cb, residual, true);
                const double a = std::clamp(raw[(dy + 1) * 3 + dx + 1], 0.0, 1.0);
                block[(dy + 1) * 3 + dx + 1] = a;
                lo = std::min(lo, a);
                hi = std::max(hi, a);
            }
        // A ramp, not a step; but for a stroke thinner than a pixel astride a pixel side
        // (its colour from its region farther on): two pixels in a row across it hold it
        // all, the third none.
        const auto astride = [&](int before, int after) {  // the row through the middle
            const double more = std::max(block[before], block[after]), less = std::min(block[before], block[after]);
            return block[4] + more > 0.8 && less < 0.2;
        };
        const bool thin_stroke = colour_label[std::size_t(best_b)] >= 0 && (astride(1, 7) || astride(3, 5));
        if (hi - lo <= 0.5 && !thin_stroke) return 0;
        out[0].x = out[1].x = x;
        out[0].y = out[1].y = y;
        const double noise = sigma_[index(x, y)] / std::sqrt(distance);  // in coverage
        plic::Line line = plic::fit_line(block, raw, noise);
        const auto line_chord = [&]() {
            if (!plic::chord(line, x, y, out[0].a.x, out[0].a.y, out[0].b.x, out[0].b.y)) return 0;
            if (noise > plic::kLowNoise) {
                fit.chord = 0, fit.line = line, fit.noise = noise;
                std::copy(raw, raw + 9, fit.raw);
            }
            return 1;
        };
        if (line.rms <= kMaxMisfit) return line_chord();
        if (two_regions) return 0;
        // No one line: a region with no smooth pixels nearby (b, whose colour was looked for
        // above) may be a stroke with both sides in the block, a band of b in a. Only in
        // clean pixels: in noise and JPEG a band's third parameter fits the error of corners
        // and junctions.
        if (noise <= plic::kLowNoise) {
            const plic::Band band = plic::fit_band(block);
            // Both sides well inside the block (a side crosses it where |t| < 1.5).
            const bool stroke = std::max(std::abs(band.t0), std::abs(band.t1)) < 1.2;
            const auto ground_beyond = [&]() {
                const double n = std::hypot(band.nx, band.ny);
                for (const double t : {band.t1 / n + kBeyondSide, band.t0 / n - kBeyondSide}) {
                    const int qx = int(std::lround(x + t * band.nx / n)), qy = int(std::lround(y + t * band.ny / n));
                    if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                    double residual;
                    if (unmix(px_.at(qx, qy), ca, cb, residual, true) > 0.5) return false;
                }
                return true;
            };
            if (stroke && band.rms <= kMaxBandMisfit && band.width() <= kMaxBandWidth &&
                (band.curvature == 0 || ground_beyond())) {
                int sides = 0;
                for (int k = 0; k < 2; ++k)
                    sides += plic::chord(band.side(k), x, y, out[sides].a.x, out[sides].a.y, out[sides].b.x,
                                         out[sides].b.y);
                return sides;
            }
        }
        if (!fit_beside_third(x, y, colours, colour_label, best_a, best_b, sigma, noise, line, raw)) return 0;
        return line_chord();
    }

    // Beside a thin stroke b, a third region's colour beyond it (an outline between two
    // colours) is neither a nor b, and read as a mixture of them it bends the block out of
    // any line (in noise, the side facing the lighter region was lost): its pixels count as
    // the share of b and that colour together, where a and b alone do not explain them.
    // Refits the block so with each region's colour that is a third colour, keeping the
    // best line (and its shares in raw); true where it fits.
    bool fit_beside_third(int x, int y, const std::vector<double>& colours, const std::vector<int>& colour_label,
                          int best_a, int best_b, double sigma, double noise, plic::Line& line, double raw[9]) const {
        const int C = px_.channels(), count = int(colours.size() / C);
        const double* ca = colours.data() + std::size_t(best_a) * C;
        const double* cb = colours.data() + std::size_t(best_b) * C;
        const double step = basis_.step(ca, cb, C);
        double two[9];  // each pixel's residual against a and b alone
        for (int i = 0; i < 9; ++i) unmix(px_.at(x + i % 3 - 1, y + i / 3 - 1), ca, cb, two[i], true);
        for (int k = 0; k < count && line.rms > kMaxMisfit; ++k) {
            const double* third = colours.data() + std::size_t(k) * C;
            if (k == best_a || k == best_b || colour_label[std::size_t(k)] < 0 ||
                basis_.step(ca, third, C) < opt_.contrast || basis_.step(cb, third, C) < opt_.contrast)
                continue;
            double third_raw[9], third_block[9];
            bool any = false;
            for (int i = 0; i < 9; ++i) {
                third_raw[i] = raw[i];
                double three, share;
                if (!explains(two[i], sigma, step) &&
                    unmix_three(px_.at(x + i % 3 - 1, y + i / 3 - 1), ca, cb, third, share, three) && three < two[i])
                    third_raw[i] = share, any = true;
                third_block[i] = std::clamp(third_raw[i], 0.0, 1.0);
            }
            if (!any) continue;
            const plic::Line refit = plic::fit_line(third_block, third_raw, noise);
            if (refit.rms < line.rms) {
                line = refit;
                std::copy(third_raw, third_raw + 9, raw);
            }
        }
        return line.rms <= kMaxMisfit;
    }

    // Every pixel's chords, row by row, and the lines fitted in noise among them; then
    // the pixel sides between pure pixels of two regions (side_chords).
    std::vector<Chord> find_chords(std::vector<NoisyFit>& fits) const {
        std::vector<std::vector<Chord>> rows(std::size_t(px_.height()));
        std::vector<std::vector<NoisyFit>> row_fits(rows.size());
        std::vector<Pure> pure(std::size_t(px_.width()) * px_.height());
        parallel_for(0, rows.size(), opt_.threads, 4, [&](std::size_t y0, std::size_t y1) {
            std::vector<double> colours;
            for (std::size_t y = y0; y < y1; ++y)
                for (int x = 0; x < px_.width(); ++x) {
                    Chord c[2];
                    NoisyFit fit;
                    const int n = pixel_chords(x, int(y), colours, c, fit, pure[index(x, int(y))]);
                    if (fit.chord >= 0) fit.chord = int(rows[y].size()), row_fits[y].push_back(fit);
                    rows[y].insert(rows[y].end(), c, c + n);
                }
        });
        side_chords(pure, rows);
        std::vector<Chord> all;
        fits.clear();
        for (std::size_t y = 0; y < rows.size(); ++y) {
            for (NoisyFit& fit : row_fits[y]) fit.chord += int(all.size()), fits.push_back(fit);
            all.insert(all.end(), rows[y].begin(), rows[y].end());
        }
        return all;
    }

    // A step between two pixels side by side, each pure in the region the other is pure
    // in (or one in the other's, across a step), lies on the side between them: moved off
    // it by the shares of the other region in each (the column-sum identity for a boundary
    // along the side). A chord of the left or upper pixel.
    void side_chords(const std::vector<Pure>& pure, std::vector<std::vector<Chord>>& rows) const {
        const int W = px_.width(), H = px_.height();
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const Pure& p = pure[index(x, y)];
                if (p.self == -1) continue;
                for (const bool across : {true, false}) {  // the right neighbour, the one below
                    const int qx = x + (across ? 1 : 0), qy = y + (across ? 0 : 1);
                    if (qx >= W || qy >= H) continue;
                    const Pure& q = pure[index(qx, qy)];
                    // Each pure in the region the other is pure in; or one of them against
                    // the other's, where the two differ by a step (a pixel pure in the
                    // ground, beside two regions of a letter's colour, takes either as its
                    // other by chance: the end of a stroke on a pixel side was lost; without
                    // the step, pure pixels of false regions in JPEG took steps 6 px off);
                    // a pixel pure in the one region nearby, which took the core's colour
                    // for its other (pure_in_local), beside one pure in another region
                    // against it (a letter's counter, too small for a region of its own,
                    // the ground's colour from the palette); and beside a stroke's core, the
                    // region's pixel may be pure against any colour (it holds none).
                    const bool regions =
                        p.self >= 0 && q.self >= 0 && p.self != q.self &&
                        ((q.self == p.other && q.other == p.self) || (p.other == kCoreLabel && q.other == p.self) ||
                         (q.other == kCoreLabel && p.other == q.self) ||
                         ((q.self == p.other || q.other == p.self) &&
                          basis_.step(px_.at(x, y), px_.at(qx, qy), px_.channels()) >= opt_.contrast));
                    const bool beside_core = (q.self == kCoreLabel && q.other == p.self && p.self >= 0) ||
                                             (p.self == kCoreLabel && p.other == q.self && q.self >= 0);
                    if (!regions && !beside_core) continue;
                    // Each one's share of the other's region, where it measured that.
                    const double p_share = p.other == q.self ? p.share : 0.0;
                    const double q_share = q.other == p.self ? q.share : 0.0;
                    const double at = 0.5 + q_share - p_share;  // from the pixel's centre
                    Chord c{x, y, {}, {}};
                    if (across)
                        c.a = {x + at, y - 0.5}, c.b = {x + at, y + 0.5};
                    else
                        c.a = {x - 0.5, y + at}, c.b = {x + 0.5, y + at};
                    rows[std::size_t(y)].push_back(c);
                }
            }
    }

    // In noise a line is fitted to the whole 3 x 3 block, and so cuts a curve short (a disc
    // of radius 3 came out 0.2 px small in JPEG), and one pixel's error moves it: each such
    // line is fitted again, bent as a parabola through the middles of the chords around it
    // bends; then moved onto the parabola through the middles of the bent chords around it.
    void bend_chords(std::vector<Chord>& chords, const std::vector<NoisyFit>& fits) const {
        std::vector<plic::Line> lines(fits.size());
        for (const bool smooth : {false, true}) {
            const ChordsAt chords_at(chords, px_.width(), px_.height());
            std::vector<Chord> moved(chords);
            parallel_for(0, fits.size(), opt_.threads, 64, [&](std::size_t f0, std::size_t f1) {
                for (std::size_t f = f0; f < f1; ++f) {
                    const NoisyFit& fit = fits[f];
                    const Chord& c = chords[std::size_t(fit.chord)];
                    plic::Line& line = lines[f];
                    if (!smooth) line = fit.line;
                    const double norm = std::hypot(line.nx, line.ny), ex = line.nx / norm, ey = line.ny / norm;
                    double h[3];  // the parabola h = h0 + h1 s + h2 s^2, along (ex, ey)
                    if (!neighbours_parabola(chords, chords_at, c.x, c.y, ex, ey, h)) continue;
                    plic::Line next = line;
                    if (!smooth) {
                        next = plic::fit_line_in_noise(fit.line, fit.raw, fit.noise,
                                                       std::clamp(2.0 * h[2], -kMaxCurvature, kMaxCurvature));
                    } else {
                        const double mx = 0.5 * (c.a.x + c.b.x) - c.x, my = 0.5 * (c.a.y + c.b.y) - c.y;
                        const double s = -ey * mx + ex * my, along = ex * mx + ey * my;
                        // The offset's unit is the normal's L1 scaling.
                        next.t += (h[0] + h[1] * s + h[2] * s * s - along) * (std::abs(ex) + std::abs(ey));
                    }
                    Chord out = c;
                    if (plic::chord(next, c.x, c.y, out.a.x, out.a.y, out.b.x, out.b.y))
                        moved[std::size_t(fit.chord)] = out, line = next;
                }
            });
            chords = std::move(moved);
        }
    }

    // The parabola through the middles of the chords of the 5 x 5 block around pixel (x, y)
    // that run along the unit normal (ex, ey)'s line, in its frame: h along the normal from
    // the pixel's centre, s along the line. False where too few of them spread along it, or
    // they do not lie on one (a corner).
    bool neighbours_parabola(const std::vector<Chord>& chords, const ChordsAt& chords_at, int x, int y, double ex,
                             double ey, double coef[3]) const {
        // Normal equations of h = a + b s + c s^2.
        double m[3][3] = {}, r[3] = {}, s_lo = 0, s_hi = 0;
        double hs[25], ss[25];
        int n = 0;
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= px_.width() || qy >= px_.height()) continue;
                const std::size_t q = index(qx, qy);
                if (chords_at.end(q) - chords_at.begin(q) != 1) continue;  // a stroke's two sides: not one curve
                const Chord& c = chords[std::size_t(chords_at.begin(q))];
                const double ux = c.b.x - c.a.x, uy = c.b.y - c.a.y, length = std::hypot(ux, uy);
                if (!(length > 1e-6) || std::abs(-ey * ux + ex * uy) < kAlongCosine * length) continue;
                const double mx = 0.5 * (c.a.x + c.b.x) - x, my = 0.5 * (c.a.y + c.b.y) - y;
                const double s = -ey * mx + ex * my, h = ex * mx + ey * my;
                if (std::abs(h) > 1.5) continue;
                const double basis[3] = {1.0, s, s * s};
                for (int i = 0; i < 3; ++i) {
                    for (int j = 0; j < 3; ++j) m[i][j] += basis[i] * basis[j];
                    r[i] += basis[i] * h;
                }
                s_lo = std::min(s_lo, s), s_hi = std::max(s_hi, s);
                hs[n] = h, ss[n] = s, ++n;
            }
        if (n < 5 || s_lo > -kMinReach || s_hi < kMinReach) return false;
        if (!solve3(m, r, coef)) return false;
        double squares = 0;
        for (int i = 0; i < n; ++i) {
            const double e = hs[i] - (coef[0] + coef[1] * ss[i] + coef[2] * ss[i] * ss[i]);
            squares += e * e;
        }
        return squares / (n - 3) <= kMaxBendMisfit * kMaxBendMisfit;
    }

    // Chord ends of neighbouring pixels that meet become one point; dangling ends that face
    // each other across a corner are joined at their lines' crossing.
    void chain(const std::vector<Chord>& chords, Detected& out) const {
        const int W = px_.width(), H = px_.height();
        const ChordsAt chords_at(chords, W, H);
        const auto end = [&](std::size_t e) { return e % 2 ? chords[e / 2].b : chords[e / 2].a; };
        UnionFind uf(chords.size() * 2);
        for (std::size_t i = 0; i < chords.size(); ++i)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    // The pixel's own other chord too: a stroke's sides meet at its tip.
                    const int qx = chords[i].x + dx, qy = chords[i].y + dy;
                    if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;
                    const std::size_t q = index(qx, qy);
                    for (int j = std::max(chords_at.begin(q), int(i) + 1); j < chords_at.end(q); ++j) {
                        for (int ei = 0; ei < 2; ++ei)
                            for (int ej = 0; ej < 2; ++ej)
                                if (dist(end(2 * i + ei), end(2 * std::size_t(j) + ej)) < kJoinRadius)
                                    uf.join(2 * i + ei, 2 * std::size_t(j) + ej);
                    }
                }
        // One node per joined set, at the mean of its ends.
        PointGraph graph;
        std::vector<int> node_of(chords.size() * 2, -1), members;
        for (std::size_t e = 0; e < node_of.size(); ++e) {
            const std::size_t r = uf.find(e);
            if (node_of[r] < 0) {
                node_of[r] = int(graph.nodes.size());
                graph.nodes.push_back({0, 0});
                members.push_back(0);
            }
            node_of[e] = node_of[r];
            Point& p = graph.nodes[std::size_t(node_of[e])];
            const Point q = end(e);
            p.x += q.x;
            p.y += q.y;
            ++members[std::size_t(node_of[e])];
        }
        for (std::size_t k = 0; k < graph.nodes.size(); ++k) {
            graph.nodes[k].x /= members[k];
            graph.nodes[k].y /= members[k];
        }
        std::vector<int> degree(graph.nodes.size(), 0);
        std::vector<std::vector<int>> next(graph.nodes.size());  // each node's neighbours
        std::vector<int> edge_of(chords.size(), -1);  // each chord's edge in the graph
        for (std::size_t i = 0; i < chords.size(); ++i) {
            const int a = node_of[2 * i], b = node_of[2 * i + 1];
            if (a == b) continue;
            // Chords between the same two nodes (both sides of a wedge's thin end, two
            // pixels' chords at a notch) are one edge: two would make both nodes junctions.
            const auto& around = next[std::size_t(a)];
            if (std::find(around.begin(), around.end(), b) != around.end()) continue;
            edge_of[i] = int(graph.edges.size());
            graph.edges.emplace_back(a, b);
            ++degree[std::size_t(a)];
            ++degree[std::size_t(b)];
            next[std::size_t(a)].push_back(b);
            next[std::size_t(b)].push_back(a);
        }
        close_gaps(graph, degree, next);
        join_ends_to_lines(graph, degree, next, chords_at, edge_of);
        int junctions = 0;
        std::set<std::pair<double, double>> junction_at;
        for (std::size_t k = 0; k < degree.size(); ++k)
            if (degree[k] >= 3) ++junctions, junction_at.emplace(graph.nodes[k].x, graph.nodes[k].y);
        out.report.junctions = junctions;
        const auto junction = [&](Point p) { return junction_at.count({p.x, p.y}) > 0; };
        // Each polyline finished on the threads (its corners, stubs and length its own; loops,
        // which come last, cost most), kept in order.
        std::vector<Polyline> lines = chain_polylines(graph);
        const refinement::SegmentGrid found(lines, W, H, 1.0);
        std::vector<char> kept(lines.size(), 0);
        parallel_for_dynamic(0, lines.size(), opt_.threads, 8, [&](std::size_t l0, std::size_t l1) {
            for (std::size_t l = l0; l < l1; ++l) {
                Polyline& line = lines[l];
                corners::sharpen(line, [this, &found](const Point* cut, int nc, Point* sharp, int ns, int corner) {
                    // A needle's tip turns too far for one side polygon (its arms, continued,
                    // cross): taken as it is, as its arms' length and straightness tell, unless
                    // the pixel halfway from its cut to it is smooth (a short stroke's sides lean
                    // together, and cross far beyond its cap).
                    const Point u{sharp[1].x - sharp[0].x, sharp[1].y - sharp[0].y};
                    const Point w{sharp[ns - 1].x - sharp[ns - 2].x, sharp[ns - 1].y - sharp[ns - 2].y};
                    if (std::abs(std::atan2(u.x * w.y - u.y * w.x, u.x * w.x + u.y * w.y)) > kMaxJudgedTurn) {
                        const Point tip = sharp[corner], a = sharp[corner - 1], b = sharp[corner + 1];
                        const int x = int(std::lround(0.5 * tip.x + 0.25 * (a.x + b.x)));
                        const int y = int(std::lround(0.5 * tip.y + 0.25 * (a.y + b.y)));
                        if (x >= 0 && y >= 0 && x < px_.width() && y < px_.height() && smooth_[index(x, y)]) return false;
                        return tip_explained(a, tip, b);
                    }
                    return place_corner(cut, nc, sharp, ns, corner, found);
                });
                place_vertices(line, found, junction(line.front()));
                square_stubs(line, found);
                if (line.size() > 8 && line.front() == line.back() && !junction(line.front())) {
                    // A loop's stub may straddle where it starts: so too with it started halfway.
                    line.pop_back();
                    std::rotate(line.begin(), line.begin() + std::ptrdiff_t(line.size() / 2), line.end());
                    line.push_back(line.front());
                    square_stubs(line, found);
                }
                double length = 0;
                for (std::size_t k = 1; k < line.size(); ++k) length += dist(line[k - 1], line[k]);
                // Short pieces are noise, but for those between two junctions: the graph's own.
                const bool linking = line.front() != line.back() && junction(line.front()) && junction(line.back());
                kept[l] = length >= opt_.min_length || linking;
                if (kept[l]) line = curves::through_curve(line, [&](Point p) { return junction(p) || !clean(p, curves::kMaxError); });
            }
        });
        for (std::size_t l = 0; l < lines.size(); ++l)
            if (kept[l]) out.polylines.push_back(std::move(lines[l]));
        out.report.polylines = int(out.polylines.size());
    }

    // Whether a tip put beyond a cut from a to b (a needle's, or where two dangling ends'
    // arms cross) is what the pixels wholly beyond the cut show: two flat colours, in and
    // out of the triangle a, tip, b, explain them within kShapeMisfit of their contrast and
    // twice their noise. Where the areas cannot part two colours (a tip too small or thin
    // for the pixels to tell) they do not refuse it.
    bool tip_explained(Point a, Point tip, Point b) const {
        using namespace refinement;
        SidePolygon triangle;
        triangle.corners[0] = a, triangle.corners[1] = tip, triangle.corners[2] = b;
        triangle.count = 3;
        const double turn = (tip.x - a.x) * (b.y - a.y) - (tip.y - a.y) * (b.x - a.x);
        triangle.orientation = turn < 0 ? -1.0 : 1.0;
        // Beyond the cut: the side of the line through a and b that the tip is on.
        const double nx = -(b.y - a.y), ny = b.x - a.x;
        const double side = nx * (tip.x - a.x) + ny * (tip.y - a.y) > 0 ? 1.0 : -1.0;
        const auto beyond = [&](double px, double py) { return side * (nx * (px - a.x) + ny * (py - a.y)) > 0; };
        std::array<double, kMaxPixels> area;
        std::array<const float*, kMaxPixels> values;
        int count = 0;
        double variance = 0;
        const int x0 = int(std::floor(std::min({a.x, b.x, tip.x}))) - 1, x1 = int(std::ceil(std::max({a.x, b.x, tip.x}))) + 1;
        const int y0 = int(std::floor(std::min({a.y, b.y, tip.y}))) - 1, y1 = int(std::ceil(std::max({a.y, b.y, tip.y}))) + 1;
        for (int y = std::max(y0, 0); y <= std::min(y1, px_.height() - 1); ++y)
            for (int x = std::max(x0, 0); x <= std::min(x1, px_.width() - 1) && count < kMaxPixels; ++x) {
                if (!(beyond(x - 0.5, y - 0.5) && beyond(x + 0.5, y - 0.5) && beyond(x - 0.5, y + 0.5) &&
                      beyond(x + 0.5, y + 0.5)))
                    continue;
                const double covered = covered_area(triangle, x, y);
                if (!std::isfinite(covered)) return true;
                area[std::size_t(count)] = covered;
                values[std::size_t(count++)] = px_.at(x, y);
                variance += double(sigma_[index(x, y)]) * sigma_[index(x, y)];
            }
        const TwoColourFit fit = fit_two_colours(area.data(), values.data(), count, px_.channels(), 0.0);
        if (!fit.ok) return true;
        // A residual's length over the channels: the noise's is about sqrt(C) sigma.
        const double noise = std::sqrt(variance / count * px_.channels());
        return std::sqrt(fit.loss / count) <= kShapeMisfit * fit.contrast + 2.0 * noise;
    }

    // A chain continued straight past its ends, as its side polygon is: what of the
    // boundaries near it is its own.
    struct OwnChain {
        const Point* chain;
        int n;
        Point before{}, after{};
        OwnChain(const Point* c, int count) : chain(c), n(count) {
            if (n < 2) return;
            const double reach = kCornerReach + 1.0;
            const auto continued = [&](Point from, Point to) {  // to, moved on `reach` away from `from`
                const double d = dist(from, to);
                return d > 1e-9 ? Point{to.x + reach * (to.x - from.x) / d, to.y + reach * (to.y - from.y) / d} : to;
            };
            before = continued(chain[1], chain[0]), after = continued(chain[n - 2], chain[n - 1]);
        }
        bool on(Point q) const {
            using refinement::segment_distance;
            if (segment_distance(q, before, chain[0]) < kOnChain || segment_distance(q, chain[n - 1], after) < kOnChain)
                return true;
            for (int k = 0; k + 1 < n; ++k)
                if (segment_distance(q, chain[k], chain[k + 1]) < kOnChain) return true;
            return false;
        }
        // Whether a boundary other than the chain passes within refinement::kForeign of p.
        bool foreign_near(Point p, const refinement::SegmentGrid& others) const {
            return others.foreign_near(p, [&](int, int, Point a, Point b) { return on(a) && on(b); });
        }
    };

    // The pixels whose centres lie within kCornerReach of `centre`, those another boundary
    // than `chain` comes near (OwnChain::foreign_near) left out where `others` is given: they mix in
    // a third colour (a thin stroke's other side), and two flat colours do not explain them.
    struct Window {
        int count = 0;
        std::array<int, refinement::kMaxPixels> x, y;
    };
    Window window(Point centre, const Point* chain, int n, const refinement::SegmentGrid* others) const {
        Window w;
        const OwnChain own(chain, others ? n : 0);  // (no chain without others)
        for (int y = int(std::ceil(centre.y - kCornerReach)); y <= int(std::floor(centre.y + kCornerReach)); ++y)
            for (int x = int(std::ceil(centre.x - kCornerReach)); x <= int(std::floor(centre.x + kCornerReach)); ++x) {
                if (x < 0 || y < 0 || x >= px_.width() || y >= px_.height() || w.count == refinement::kMaxPixels) continue;
                if (std::hypot(x - centre.x, y - centre.y) > kCornerReach) continue;
                if (others && own.foreign_near(Point{double(x), double(y)}, *others)) continue;
                w.x[std::size_t(w.count)] = x, w.y[std::size_t(w.count++)] = y;
            }
        return w;
    }

    // How well two flat colours either side of `chain` explain the pixels of `window`:
    // their misfit as refinement fits them (plain least squares), infinite where the areas
    // cannot part the colours; relative: its RMS over their contrast.
    double chain_misfit(const Point* chain, int n, const Window& window, double* relative = nullptr) const {
        using namespace refinement;
        if (n > kMaxChain || window.count < kMinWindow) return INFINITY;
        const SidePolygon side = side_polygon(chain, n, kCornerReach + 1.0);
        std::array<double, kMaxPixels> area;
        std::array<const float*, kMaxPixels> values;
        for (int i = 0; i < window.count; ++i) {
            const int x = window.x[std::size_t(i)], y = window.y[std::size_t(i)];
            area[std::size_t(i)] = covered_area(side, x, y);
            if (!std::isfinite(area[std::size_t(i)])) return INFINITY;
            values[std::size_t(i)] = px_.at(x, y);
        }
        const TwoColourFit fit = fit_two_colours(area.data(), values.data(), window.count, px_.channels(), 0.0);
        if (relative) *relative = fit.ok && fit.contrast > 0 ? std::sqrt(fit.loss / window.count) / fit.contrast : INFINITY;
        return fit.ok ? fit.loss : INFINITY;
    }
    // The same over every pixel within kCornerReach of `centre`.
    double chain_misfit(const Point* chain, int n, Point centre, double* relative = nullptr) const {
        return chain_misfit(chain, n, window(centre, chain, n, nullptr), relative);
    }

    // A stub on a straight side, less than a pixel deep (a crossbar's end beside its stem,
    // a serif): each pixel's chord follows the stub's mean depth over it, so the side bulges
    // out in a wedge. Where the side runs on straight before it and comes back to its line
    // within kMaxStub after, the bulge is put square (a rectangle off the side, placed on a
    // grid of kStubStep, then of kCornerStep) where that misfits the pixels less.
    void square_stubs(Polyline& line, const refinement::SegmentGrid& others) const {
        int n = int(line.size());
        for (int i = 2; i + 3 < n; ++i) {
            // The arm: back from line[i] for corners::kMinArm, straight.
            Point arm[10] = {line[std::size_t(i)]};
            int count = 1;
            double length = 0;
            for (; length < corners::kMinArm && count < 10 && i - count >= 0; ++count) {
                arm[count] = line[std::size_t(i - count)];
                length += dist(arm[count], arm[count - 1]);
            }
            if (length < corners::kMinArm || !corners::straight(arm, std::size_t(count))) continue;
            const Point o = arm[0];
            const double la = dist(arm[0], arm[count - 1]);
            const Point t{(o.x - arm[count - 1].x) / la, (o.y - arm[count - 1].y) / la}, nrm{-t.y, t.x};
            const auto along = [&](Point p) { return (p.x - o.x) * t.x + (p.y - o.y) * t.y; };
            const auto off = [&](Point p) { return (p.x - o.x) * nrm.x + (p.y - o.y) * nrm.y; };
            // The bulge: points off the line, to one side, until one back on it.
            int back = -1;
            double side = 0, deepest = 0;
            for (int j = i + 1; j < n && along(line[std::size_t(j)]) <= kMaxStub; ++j) {
                const double d = off(line[std::size_t(j)]);
                if (deepest >= kStubMinDepth && std::abs(d) <= kStubOnLine) {
                    back = j;
                    break;
                }
                if (side == 0) side = d > 0 ? 1 : -1;
                if (d * side < 0) break;
                deepest = std::max(deepest, std::abs(d));
            }
            if (back < 0 || back + 1 >= n || back - i < 2 || deepest < kStubMinDepth || back - i + 3 > refinement::kMaxChain)
                continue;
            const Point mid = line[std::size_t((i + back) / 2)];
            if (!clean(mid)) continue;
            Point chain[refinement::kMaxChain];
            int nc = 0;
            for (int k = i - 1; k <= back + 1; ++k) chain[nc++] = line[std::size_t(k)];
            const Window pixels = window(mid, chain, nc, &others);
            const double bulge = chain_misfit(chain, nc, pixels);
            const double end = along(line[std::size_t(back)]);
            if (!(bulge < INFINITY)) continue;
            Point stub[8] = {line[std::size_t(i - 1)], o, {}, {}, {}, {}, line[std::size_t(back)], line[std::size_t(back + 1)]};
            const auto place = [&](double s1, double s2, double depth) {
                const double d = side * depth;
                stub[2] = {o.x + s1 * t.x, o.y + s1 * t.y};
                stub[3] = {stub[2].x + d * nrm.x, stub[2].y + d * nrm.y};
                stub[5] = {o.x + s2 * t.x, o.y + s2 * t.y};
                stub[4] = {stub[5].x + d * nrm.x, stub[5].y + d * nrm.y};
                return chain_misfit(stub, 8, pixels);
            };
            double best = INFINITY, b1 = 0, b2 = 0, bd = 0;
            // Its corners apart from the side's points (s1 > 0, s2 < end).
            for (double s1 = kStubStep; s1 < end - 2 * kStubStep; s1 += kStubStep)
                for (double s2 = s1 + kStubStep; s2 < end - 0.5 * kStubStep; s2 += kStubStep)
                    for (double depth = kStubStep; depth <= deepest + kStubStep; depth += kStubStep) {
                        const double m = place(s1, s2, depth);
                        if (m < best) best = m, b1 = s1, b2 = s2, bd = depth;
                    }
            const double c1 = b1, c2 = b2, cd = bd;
            for (int k1 = -2; k1 <= 2; ++k1)
                for (int k2 = -2; k2 <= 2; ++k2)
                    for (int kd = -2; kd <= 2; ++kd) {
                        const double s1 = c1 + k1 * kCornerStep, s2 = c2 + k2 * kCornerStep, depth = cd + kd * kCornerStep;
                        if (s1 < kCornerStep || s2 > end - kCornerStep || s2 - s1 < kCornerStep || depth < kCornerStep) continue;
                        const double m = place(s1, s2, depth);
                        if (m < best) best = m, b1 = s1, b2 = s2, bd = depth;
                    }
            if (!(best < bulge)) continue;
            place(b1, b2, bd);
            line.erase(line.begin() + i + 1, line.begin() + back);
            line.insert(line.begin() + i + 1, stub + 2, stub + 6);
            n = int(line.size());
            i += 5;  // on past the stub
        }
    }

    // A corner put back at sharp[corner], where its arms cross, moved to where the pixels
    // near it put it (the arms' last chords bend towards the corner, and so their crossing
    // is off): where chain_misfit is least, over a grid of kCornerStep. True when that
    // misfits less than the cut: a rounded corner's cut between straight arms is no cut
    // corner.
    bool place_corner(const Point* cut, int nc, Point* sharp, int ns, int corner,
                      const refinement::SegmentGrid& others) const {
        const Point at = sharp[corner];
        const Window pixels = window(at, cut, nc, &others);
        double best = INFINITY;
        Point best_at = at;
        for (int j = -kCornerSteps; j <= kCornerSteps; ++j)
            for (int i = -kCornerSteps; i <= kCornerSteps; ++i) {
                sharp[corner] = {at.x + i * kCornerStep, at.y + j * kCornerStep};
                const double m = chain_misfit(sharp, ns, pixels);
                if (m < best) best = m, best_at = sharp[corner];
            }
        sharp[corner] = best_at;
        // A corner near another boundary changes pixels the window left out: not told.
        return best < chain_misfit(cut, nc, pixels) && !OwnChain(cut, nc).foreign_near(best_at, others);
    }

    // Each vertex where the line turns 30 degrees or more (corners::turns; a corner whose
    // chords met in the corner pixel, a notch where two curves meet) moved along its
    // bisector to where the pixels put it: where two flat colours either side of it and its two neighbours each
    // way, over the pixels no other boundary comes near, misfit least, from kVertexStepsBack
    // steps of kCornerStep behind it to kVertexSteps on. Taken where that misfits
    // kVertexGain times less (kFarVertexGain, where its old place is off its new segments),
    // within kShapeMisfit. A line's ends stay (junctions share them), and so does a loop's
    // start where it is a junction (`fixed_front`).
    void place_vertices(Polyline& line, const refinement::SegmentGrid& others, bool fixed_front) const {
        const bool closed = line.size() > 3 && line.front() == line.back();
        const int n = int(line.size()) - (closed ? 1 : 0);
        if (n < 3) return;
        const auto at = [&](int k) -> Point& { return line[std::size_t(closed ? (k % n + n) % n : k)]; };
        for (int k = closed && !fixed_front ? 0 : 1; k < (closed ? n : n - 1); ++k) {
            const Point a = at(k - 1), v = at(k), b = at(k + 1);
            const double lu = dist(a, v), lw = dist(b, v);
            if (!(lu > 1e-9 && lw > 1e-9)) continue;
            const Point u{(v.x - a.x) / lu, (v.y - a.y) / lu}, w{(v.x - b.x) / lw, (v.y - b.y) / lw};  // into v
            if (!corners::turns(u, w)) continue;
            const double ox = u.x + w.x, oy = u.y + w.y, lo = std::hypot(ox, oy);
            if (!(lo > 1e-9)) continue;
            const Point out{ox / lo, oy / lo};  // out of the corner, away from its neighbours
            Point chain[5];
            int nc = 0, middle = 0;
            for (int j = k - 2; j <= k + 2; ++j) {
                if (!closed && (j < 0 || j >= n)) continue;
                if (j == k) middle = nc;
                chain[nc++] = at(j);
            }
            const Window pixels = window(v, chain, nc, &others);
            Point unmoved[5];  // the chain as it was: its segments near the new place are no other boundary
            std::copy(chain, chain + nc, unmoved);
            const OwnChain own(unmoved, nc);
            const double misfit = chain_misfit(chain, nc, pixels);
            if (!(misfit < INFINITY)) continue;
            double best = misfit;
            Point best_v = v;
            // No farther out than kVertexOvershoot steps past where the lines of its
            // neighbours' segments cross (a corner's arms run on to it, a curve's bend further
            // on): in shading, two flat colours take a spike for the corner.
            int steps = kVertexSteps;
            if (middle >= 2 && middle + 2 < nc) {
                Point cross;
                const Point p0 = chain[middle - 2], p1 = chain[middle - 1], q0 = chain[middle + 2], q1 = chain[middle + 1];
                const double lp = dist(p0, p1), lq = dist(q0, q1);
                if (lp > 1e-9 && lq > 1e-9 &&
                    corners::crossing(p1, {(p1.x - p0.x) / lp, (p1.y - p0.y) / lp}, q1, {(q1.x - q0.x) / lq, (q1.y - q0.y) / lq},
                                      corners::kMaxReach, cross))
                    steps = std::min(steps, int(std::ceil(((cross.x - v.x) * out.x + (cross.y - v.y) * out.y) / kCornerStep)) + kVertexOvershoot);
            }
            for (int j = -kVertexStepsBack; j <= steps; ++j) {
                chain[middle] = {v.x + j * kCornerStep * out.x, v.y + j * kCornerStep * out.y};
                const double m = chain_misfit(chain, nc, pixels);
                if (m < best) best = m, best_v = chain[middle];
            }
            double relative = INFINITY;
            chain[middle] = best_v;
            chain_misfit(chain, nc, pixels, &relative);
            // A move off its old segments (a rounded end's vertex put out to a square corner)
            // must explain the pixels far better: the chain continues straight past its ends,
            // where a curve bends away, and a vertex moved out makes up for that too.
            const double gain = OwnChain(chain, nc).on(v) ? kVertexGain : kFarVertexGain;
            if (best < gain * misfit && relative <= kShapeMisfit && !own.foreign_near(best_v, others)) {
                at(k) = best_v;
                if (closed && k == 0) line.back() = best_v;
            }
        }
    }

    // The end of a stroke whose sides' chords stop short of it: dangling ends p and q of
    // straight arms running on side by side (from pa along u, from qb along w) are joined
    // by a cap across them, two corners as far on as the pixels put it (chain_misfit over
    // steps of kCornerStep from the farther end). False when the pixels cannot part the
    // colours there.
    bool place_cap(Point pa, Point u, Point qb, Point w, Point& cap_a, Point& cap_b) const {
        Point m{u.x + w.x, u.y + w.y};
        const double lm = std::hypot(m.x, m.y);
        m = {m.x / lm, m.y / lm};
        const double du = u.x * m.x + u.y * m.y, dw = w.x * m.x + w.y * m.y;
        const double from = std::max(pa.x * m.x + pa.y * m.y, qb.x * m.x + qb.y * m.y);
        const auto on = [&](double along, Point& a, Point& b) {  // the corners `along` m
            const double su = (along - (pa.x * m.x + pa.y * m.y)) / du, sw = (along - (qb.x * m.x + qb.y * m.y)) / dw;
            a = {pa.x + su * u.x, pa.y + su * u.y}, b = {qb.x + sw * w.x, qb.y + sw * w.y};
            return su >= 0 && sw >= 0;  // else the cap is behind an end
        };
        // The same pixels for every place: those around the middle of the farthest caps.
        Point a, b;
        on(from + 0.5 * kCapSteps * kCornerStep, a, b);
        const Point centre{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
        double best = INFINITY;
        for (int k = -kCapStepsBack; k <= kCapSteps; ++k) {
            if (!on(from + k * kCornerStep, a, b)) continue;
            const Point chain[6] = {{pa.x - u.x, pa.y - u.y}, pa, a, b, qb, {qb.x - w.x, qb.y - w.y}};
            const double misfit = chain_misfit(chain, 6, centre);
            if (misfit < best) best = misfit, cap_a = a, cap_b = b;
        }
        return best < INFINITY;
    }

    // The misfit (chain_misfit over `pixels`) of dangling ends a and b joined through the
    // `count` points `via`, each end's arm from its node `skip` nodes behind the end back
    // kJoinArm nodes (or to a junction or an end): the last chords bend towards the gap,
    // and the side polygon runs on along the chain's end segments.
    double join_misfit(const PointGraph& graph, const std::vector<std::vector<int>>& next, int a, int b, int skip,
                       const Point* via, int count, const Window& pixels) const {
        const auto arm = [&](int end, Point* out) {  // from the end back
            int n = 0;
            for (int prev = -1, node = end, k = 0; n <= kJoinArm; ++k) {
                if (k >= skip) out[n++] = graph.nodes[std::size_t(node)];
                if (!step_along(next, prev, node)) break;
            }
            return n;
        };
        Point from_a[kJoinArm + 1], from_b[kJoinArm + 1], chain[2 * kJoinArm + 4];
        const int na = arm(a, from_a), nb = arm(b, from_b);
        int n = 0;
        for (int k = na - 1; k >= 0; --k) chain[n++] = from_a[k];
        for (int k = 0; k < count; ++k) chain[n++] = via[k];
        for (int k = 0; k < nb; ++k) chain[n++] = from_b[k];
        return chain_misfit(chain, n, pixels);
    }

    // Whether a corner at `at` joining dangling ends a and b explains the pixels around it
    // better than the straight join (a rounded corner's pixel that no chord crossed leaves
    // a gap that its straight arms, continued, cross a pixel beyond).
    bool sharper_than_straight(const PointGraph& graph, const std::vector<std::vector<int>>& next, int a, int b,
                               Point at) const {
        const Window pixels = window(at, nullptr, 0, nullptr);
        return join_misfit(graph, next, a, b, 0, &at, 1, pixels) < join_misfit(graph, next, a, b, 0, nullptr, 0, pixels);
    }

    // Where the last chords out of dangling ends a and b, continued, cross within reach of
    // both (false when they do not).
    static bool last_chords_cross(const PointGraph& graph, const std::vector<std::vector<int>>& next, int a, int b,
                                  double reach, Point& at) {
        Point u, w;
        return last_chord(graph, next, a, u) && last_chord(graph, next, b, w) &&
               corners::crossing(graph.nodes[std::size_t(a)], u, graph.nodes[std::size_t(b)], w, reach, at);
    }

    // The unit direction u of the last chord out of dangling end `end` (false when it has none).
    static bool last_chord(const PointGraph& graph, const std::vector<std::vector<int>>& next, int end, Point& u) {
        const Point p = graph.nodes[std::size_t(end)], back = graph.nodes[std::size_t(next[std::size_t(end)][0])];
        const double l = std::hypot(p.x - back.x, p.y - back.y);
        if (!(l > 1e-9)) return false;
        u = {(p.x - back.x) / l, (p.y - back.y) / l};
        return true;
    }

    // Joins dangling ends a and b through a new node at `at`.
    static void join_via(PointGraph& graph, std::vector<int>& degree, std::vector<std::vector<int>>& next, int a, int b,
                         Point at) {
        const int via = int(graph.nodes.size());
        graph.nodes.push_back(at);
        degree.push_back(2);
        graph.edges.emplace_back(a, via);
        graph.edges.emplace_back(via, b);
        next[std::size_t(a)].push_back(via), next[std::size_t(b)].push_back(via);
        next.push_back({a, b});
        degree[std::size_t(a)] = degree[std::size_t(b)] = 2;
    }

    // Joins pairs of dangling ends, nearest first, at the crossing of their lines when it
    // lies ahead of both (a corner PLIC cut, a needle's tip its chords stop short of): of
    // their straight arms within kArmGapRadius, of their last chords within kGapRadius;
    // with a cap across side by side arms (a stroke's end); straight where that explains
    // the pixels better than those, or within 0.8. Then those still dangling, within
    // kLooseGapRadius.
    // next: each node's neighbours, kept up to date.
    void close_gaps(PointGraph& graph, std::vector<int>& degree, std::vector<std::vector<int>>& next) const {
        std::vector<int> ends;
        for (std::size_t k = 0; k < degree.size(); ++k)
            if (degree[k] == 1) ends.push_back(int(k));
        struct Pair {
            double d;
            int a, b;
        };
        std::vector<Pair> pairs;
        // Ends sorted by x, so that each looks only at those within reach.
        std::sort(ends.begin(), ends.end(), [&](int a, int b) { return graph.nodes[a].x < graph.nodes[b].x; });
        for (std::size_t i = 0; i < ends.size(); ++i)
            for (std::size_t j = i + 1; j < ends.size(); ++j) {
                const Point p = graph.nodes[ends[i]], q = graph.nodes[ends[j]];
                if (q.x - p.x > kArmGapRadius) break;
                const double d = std::hypot(p.x - q.x, p.y - q.y);
                if (d < kArmGapRadius && next[ends[i]][0] != ends[j]) pairs.push_back({d, ends[i], ends[j]});
            }
        std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
        // Caps only in clean pixels: in noise, the ends of broken lines side by side are capped falsely.
        for (const Pair& pr : pairs) {
            if (degree[pr.a] != 1 || degree[pr.b] != 1) continue;
            const Point p = graph.nodes[pr.a], q = graph.nodes[pr.b];
            // Directions out of each end: of its straight arm, crossing within corners'
            // reach; of its last chord, within a sample.
            Point pa, u, qb, w, at;
            bool crossed = false;
            for (int skip = 0; skip < 3 && !crossed; ++skip)
                if (straight_arm(graph, next, pr.a, skip, pa, u) && straight_arm(graph, next, pr.b, skip, qb, w))
                    crossed = corners::turns(u, w) && corners::crossing(pa, u, qb, w, corners::kMaxReach, at) &&
                              tip_explained(p, at, q) && sharper_than_straight(graph, next, pr.a, pr.b, at);
            const bool arms_crossed = crossed;
            if (!crossed && pr.d < kGapRadius) crossed = last_chords_cross(graph, next, pr.a, pr.b, 1.0, at);
            // Side by side and a stroke's width apart, the arms end in a cap.
            Point cap_a, cap_b;
            bool capped = false;
            int skip = 0;
            if (!arms_crossed && pr.d >= kMinCapWidth && clean(p) && clean(q))
                for (; skip < 3 && !capped; skip += capped ? 0 : 1)
                    capped = straight_arm(graph, next, pr.a, skip, pa, u) && straight_arm(graph, next, pr.b, skip, qb, w) &&
                             u.x * w.x + u.y * w.y >= kCapCosine && place_cap(pa, u, qb, w, cap_a, cap_b);
            // Sides too short for straight arms (a crossbar's end beside its stem, a hyphen):
            // the cap along their last chords, where those run on side by side.
            if (!arms_crossed && !capped && pr.d >= kMinCapWidth && clean(p) && clean(q) &&
                last_chord(graph, next, pr.a, u) && last_chord(graph, next, pr.b, w) &&
                u.x * w.x + u.y * w.y >= kCapCosine && place_cap(p, u, q, w, cap_a, cap_b))
                capped = true, skip = 0;
            // Whichever of the tip (the last chords' crossing), the cap and a straight join
            // explains the pixels around the gap best: a rounded end's pixel that no chord
            // crossed leaves a gap its last chords cross a pixel beyond, and a cap cuts it
            // square.
            bool straight = false;
            if (!arms_crossed && (crossed || capped)) {
                const Window pixels = window({0.5 * (p.x + q.x), 0.5 * (p.y + q.y)}, nullptr, 0, nullptr);
                const Point cap[2] = {cap_a, cap_b};
                const double as_tip = crossed ? join_misfit(graph, next, pr.a, pr.b, 0, &at, 1, pixels) : INFINITY;
                const double as_cap = capped ? join_misfit(graph, next, pr.a, pr.b, skip, cap, 2, pixels) : INFINITY;
                const double as_line = join_misfit(graph, next, pr.a, pr.b, 0, nullptr, 0, pixels);
                // Where a join's misfit is infinite, the pixels cannot tell (the chains of a tiny
                // shape wind round it): the tip, else the cap.
                if (as_line < INFINITY && (!crossed || as_tip < INFINITY) && (!capped || as_cap < INFINITY)) {
                    crossed = as_tip < as_line && as_tip <= as_cap;
                    capped = as_cap < as_line && !crossed;
                    straight = !crossed && !capped;
                } else if (crossed) {
                    capped = false;
                }
            }
            if (capped) {
                // The skipped nodes, bent towards the corners, are put evenly on the arms
                // (from the end back).
                for (const auto& [end, from, to] : {std::tuple{pr.a, pa, cap_a}, std::tuple{pr.b, qb, cap_b}}) {
                    int prev = -1, node = end;
                    for (int k = 0; k < skip; ++k) {
                        const double f = 1.0 - double(k + 1) / (skip + 1);
                        graph.nodes[std::size_t(node)] = {from.x + f * (to.x - from.x), from.y + f * (to.y - from.y)};
                        const int following = node_after(next, prev, node);
                        prev = node, node = following;
                    }
                }
                const int a = int(graph.nodes.size()), b = a + 1;
                graph.nodes.push_back(cap_a), graph.nodes.push_back(cap_b);
                degree.push_back(2), degree.push_back(2);
                graph.edges.emplace_back(pr.a, a), graph.edges.emplace_back(a, b), graph.edges.emplace_back(b, pr.b);
                next[std::size_t(pr.a)].push_back(a), next[std::size_t(pr.b)].push_back(b);
                next.push_back({pr.a, b}), next.push_back({a, pr.b});
            } else if (crossed) {
                join_via(graph, degree, next, pr.a, pr.b, at);  // the arms run on through (the next pair's may)
            } else if (straight || pr.d <= 0.8) {
                graph.edges.emplace_back(pr.a, pr.b);
                next[std::size_t(pr.a)].push_back(pr.b), next[std::size_t(pr.b)].push_back(pr.a);
            } else {
                continue;
            }
            degree[pr.a] = degree[pr.b] = 2;
        }
        Point at;
        for (const Pair& pr : pairs)
            if (degree[pr.a] == 1 && degree[pr.b] == 1 && pr.d < kLooseGapRadius &&
                last_chords_cross(graph, next, pr.a, pr.b, kLastChordReach, at))
                join_via(graph, degree, next, pr.a, pr.b, at);
        // Those still dangling in clean pixels, where two flat colours either side of the
        // join explain the pixels around it (a corner pixel that no line fits, between a
        // straight side and a curve, left a letter's counter open, and make's samples
        // there far outside the pixels' range).
        // Each join weighed on the threads (a join only ever uses dangling ends, so the
        // others' neighbours stay as they were), then made nearest first.
        std::vector<Pair> loose;
        for (const Pair& pr : pairs)
            if (degree[pr.a] == 1 && degree[pr.b] == 1 && pr.d < kLooseGapRadius && clean(graph.nodes[pr.a]) &&
                clean(graph.nodes[pr.b]))
                loose.push_back(pr);
        std::vector<Join> joins(loose.size());
        parallel_for_dynamic(0, loose.size(), opt_.threads, 8, [&](std::size_t k0, std::size_t k1) {
            for (std::size_t k = k0; k < k1; ++k) joins[k] = best_join(graph, next, loose[k].a, loose[k].b);
        });
        for (std::size_t k = 0; k < loose.size(); ++k) {
            const int a = loose[k].a, b = loose[k].b;
            if (!joins[k].ok || degree[a] != 1 || degree[b] != 1) continue;
            int prev = a;  // the new nodes between a and b, in order
            for (int m = 0; m < joins[k].count; ++m) {
                const int node = int(graph.nodes.size());
                graph.nodes.push_back(joins[k].via[m]);
                degree.push_back(2);
                next.push_back({prev});
                graph.edges.emplace_back(prev, node);
                next[std::size_t(prev)].push_back(node);
                prev = node;
            }
            graph.edges.emplace_back(prev, b);
            next[std::size_t(prev)].push_back(b), next[std::size_t(b)].push_back(prev);
            degree[std::size_t(a)] = degree[std::size_t(b)] = 2;
        }
    }

    // A join of two dangling ends: through `count` new nodes (none: straight).
    struct Join {
        bool ok = false;
        int count = 0;
        Point via[2];
    };

    // The join of dangling ends a and b: straight, through a corner on the line of either's last
    // chord, or with a cap across both lines (a stroke's end), the corners on a grid of
    // kGapCornerStep up to kGapCornerReach on: whichever two flat colours either side fit the
    // pixels around the gap best, where they fit within kShapeMisfit and the pixels beyond
    // the gap show a corner's tip (tip_explained); a corner more only where it misfits
    // kSimplerGain times less.
    Join best_join(const PointGraph& graph, const std::vector<std::vector<int>>& next, int a, int b) const {
        const Point p = graph.nodes[std::size_t(a)], q = graph.nodes[std::size_t(b)];
        const Point pp = graph.nodes[std::size_t(next[std::size_t(a)][0])];
        const Point qq = graph.nodes[std::size_t(next[std::size_t(b)][0])];
        Point u, w;
        if (!last_chord(graph, next, a, u) || !last_chord(graph, next, b, w)) return {};
        const Point middle{0.5 * (p.x + q.x), 0.5 * (p.y + q.y)};
        // The least misfit through 0, 1 and 2 new corners, and those corners.
        double best[3] = {INFINITY, INFINITY, INFINITY}, relative[3] = {INFINITY, INFINITY, INFINITY};
        Point via[3][2];
        const auto consider = [&](const Point* corners, int count, bool tip) {
            Point chain[6] = {pp, p};
            std::copy(corners, corners + count, chain + 2);
            chain[2 + count] = q, chain[3 + count] = qq;
            double r = INFINITY;
            const double misfit = chain_misfit(chain, 4 + count, middle, &r);
            if (misfit < best[count] && (!tip || tip_explained(p, corners[0], q))) {
                best[count] = misfit, relative[count] = r;
                std::copy(corners, corners + count, via[count]);
            }
        };
        consider(nullptr, 0, false);
        for (int k = 1; k * kGapCornerStep <= kGapCornerReach + 1e-9; ++k) {
            const double s = k * kGapCornerStep;
            const Point corners[2] = {{p.x + s * u.x, p.y + s * u.y}, {q.x + s * w.x, q.y + s * w.y}};
            consider(corners, 1, true);
            consider(corners + 1, 1, true);
            consider(corners, 2, false);
        }
        // Two about equally good (a spike of no area beside a corner) mean the simpler one.
        int count = best[1] < kSimplerGain * best[0] ? 1 : 0;
        if (best[2] < kSimplerGain * best[count]) count = 2;
        Join join;
        join.ok = relative[count] <= kShapeMisfit;
        join.count = count;
        std::copy(via[count], via[count] + count, join.via);
        return join;
    }

    // The line of dangling end `end`'s arm: through its node `skip` nodes behind the end,
    // at, and on through nodes of degree 2 for corners::kMinArm or more, its nodes that near
    // one line; u, its unit direction out of the end. (The end's own chord may bend towards
    // a corner its block holds: skip 1.)
    bool straight_arm(const PointGraph& graph, const std::vector<std::vector<int>>& next, int end, int skip,
                      Point& at, Point& u) const {
        int prev = -1, node = end;
        const auto step = [&]() { return step_along(next, prev, node); };
        for (int k = 0; k < skip; ++k)
            if (!step()) return false;
        Point arm[10] = {graph.nodes[std::size_t(node)]};  // from `at` back
        int n = 1;
        for (double length = 0; length < corners::kMinArm; ++n) {
            if (n == 10 || !step()) return false;
            arm[n] = graph.nodes[std::size_t(node)];
            length += std::hypot(arm[n].x - arm[n - 1].x, arm[n].y - arm[n - 1].y);
        }
        at = arm[0];
        const Point back = arm[n - 1];
        const double d = std::hypot(at.x - back.x, at.y - back.y);
        if (!(d > 1e-9) || !corners::straight(arm, std::size_t(n))) return false;
        u = {(at.x - back.x) / d, (at.y - back.y) / d};
        return true;
    }

    // A dangling end that runs into another line within kTeeReach (an arm of a T or Y the
    // chords did not meet) ends on it: the line's edge is split at the crossing, which
    // becomes a junction. Looked for among the chords of the pixels around the end.
    // next: each node's neighbours (as close_gaps left them), to measure an arm from its end.
    void join_ends_to_lines(PointGraph& graph, std::vector<int>& degree, const std::vector<std::vector<int>>& next,
                            const ChordsAt& chords_at, const std::vector<int>& edge_of) const {
        const int W = px_.width(), H = px_.height();
        const std::size_t dangling = degree.size();
        const auto arm_length = [&](int end) {  // up to kMinArm
            double length = 0;
            for (int prev = -1, at = end; length < kMinArm;) {
                int step = -1;
                for (const int n : next[std::size_t(at)]) if (n != prev) step = n;
                if (step < 0) break;
                length += std::hypot(graph.nodes[std::size_t(step)].x - graph.nodes[std::size_t(at)].x,
                                     graph.nodes[std::size_t(step)].y - graph.nodes[std::size_t(at)].y);
                if (next[std::size_t(step)].size() != 2) break;
                prev = at, at = step;
            }
            return length;
        };
        for (std::size_t k = 0; k < dangling; ++k) {
            if (degree[k] != 1 || next[k].size() != 1 || arm_length(int(k)) < kMinArm) continue;
            const Point p = graph.nodes[k], back = graph.nodes[std::size_t(next[k][0])];
            const double len = std::hypot(p.x - back.x, p.y - back.y);
            if (!(len > 1e-9)) continue;
            const double ux = (p.x - back.x) / len, uy = (p.y - back.y) / len;
            double best = kTeeReach;
            int best_edge = -1;
            const int cx = int(std::lround(p.x)), cy = int(std::lround(p.y));
            for (int y = std::max(0, cy - 2); y <= std::min(H - 1, cy + 2); ++y)
                for (int x = std::max(0, cx - 2); x <= std::min(W - 1, cx + 2); ++x)
                    for (int c = chords_at.begin(index(x, y)); c < chords_at.end(index(x, y)); ++c) {
                        if (edge_of[std::size_t(c)] < 0) continue;
                        const auto [a, b] = graph.edges[std::size_t(edge_of[std::size_t(c)])];
                        if (a == int(k) || b == int(k) || a == next[k][0] || b == next[k][0]) continue;
                        // Where the ray from the end along its direction crosses the edge.
                        const Point pa = graph.nodes[std::size_t(a)], pb = graph.nodes[std::size_t(b)];
                        const double ex = pb.x - pa.x, ey = pb.y - pa.y, den = ux * ey - uy * ex;
                        // Arms meet lines across (a T, a Y); a line alongside is another edge.
                        if (!(std::abs(den) >= kTeeSine * std::hypot(ex, ey))) continue;
                        const double t = ((pa.x - p.x) * ey - (pa.y - p.y) * ex) / den;   // along the ray
                        const double u = ((pa.x - p.x) * uy - (pa.y - p.y) * ux) / den;   // along the edge
                        if (t > 0 && t < best && u >= 0 && u <= 1) best = t, best_edge = edge_of[std::size_t(c)];
                    }
            if (best_edge < 0) continue;
            auto& [a, b] = graph.edges[std::size_t(best_edge)];
            const int at = int(graph.nodes.size()), old_b = b;
            graph.nodes.push_back({p.x + best * ux, p.y + best * uy});
            b = at;
            graph.edges.emplace_back(at, old_b);
            graph.edges.emplace_back(int(k), at);
            degree.push_back(3);
            degree[k] = 2;
        }
    }

    const Pixels& px_;
    const ColourBasis& basis_;
    const DetectOptions& opt_;
    double noise_ = 0;
    int regions_ = 0;
    std::vector<float> plane_, misfit_, rms_, slope_;
    std::vector<float> sigma_;  // each pixel's error: noise and compression (estimate_local_error)
    std::vector<std::uint8_t> smooth_, inner_;
    std::vector<double> palette_;  // each region's mean colour
    std::vector<std::uint8_t> uniform_;  // regions of one colour (make_palette says how close)
    std::vector<int> label_;
};

}  // namespace

void detect_boundaries(Detected& out, const float* pixels, int width, int height, int channels,
                       const DetectOptions& options) {
    if (width < 1 || height < 1 || channels < 1)
        throw Error("detect_boundaries: pixels must have at least 1 x 1 pixels and 1 channel, got " +
                    std::to_string(width) + " x " + std::to_string(height) + " x " + std::to_string(channels));
    if (!(options.contrast > 0) || !std::isfinite(options.contrast))
        throw Error("detect_boundaries: contrast must be a positive number, got " + std::to_string(options.contrast));
    if (!(options.min_length >= 0) || !std::isfinite(options.min_length))
        throw Error("detect_boundaries: min_length must be 0 or more, got " + std::to_string(options.min_length));
    if (options.min_region < 1)
        throw Error("detect_boundaries: min_region must be 1 or more, got " + std::to_string(options.min_region));
    out = Detected{};
    // The planes (3 floats a channel), misfits, labels and flags of every pixel, the pixels
    // in the working colour basis, each pixel's error and the block ranges found for it.
    check_fits_in_memory(double(width) * height * (20.0 * channels + 68.0), "detect_boundaries' tables of " +
                         std::to_string(width) + " x " + std::to_string(height) + " pixels");
    const WeighedPixels weighed(pixels, width, height, channels, options.contrast, options.threads);
    const Pixels& px = weighed.pixels();
    Detector(px, weighed.basis(), options).run(out);
}

Detected detect_boundaries(const float* pixels, int width, int height, int channels, const DetectOptions& options) {
    Detected out;
    detect_boundaries(out, pixels, width, height, channels, options);
    return out;
}

Rasterized rasterize_detected(const Image& pixels, const RasterizeOptions& raster_options, DetectOptions options) {
    options.threads = raster_options.threads;
    const Detected found = detect_boundaries(pixels.samples(), pixels.width(), pixels.height(), pixels.channels(), options);
    return rasterize(found.polylines, pixels.width(), pixels.height(), raster_options);
}

}  // namespace bixels
