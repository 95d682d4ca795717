#include "bixels/refine.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "bixels/boundary_graph.hpp"
#include "bixels/detect.hpp"
#include "bixels/error.hpp"
#include "bixels/parallel.hpp"
#include "bixels/render.hpp"
#include "boundaries/curve_through.hpp"
#include "boundaries/pixel_error.hpp"
#include "boundaries/segment_grid.hpp"
#include "boundaries/two_colour_fit.hpp"
#include "detail/finite_pixels.hpp"

namespace bixels {

namespace {

using refinement::kMaxChain;
using refinement::kMaxPixels;
using refinement::segment_distance;
using refinement::SegmentGrid;

constexpr int kChainHalf = 2;        // neighbours on each side of a point in its local chain
constexpr int kGeometryExtra = 2;    // further points on each side shaping the chain's areas
constexpr double kReach = 2.0;       // pixels whose centre is this near the chain take part
constexpr double kHalfDiagonal = 0.7072;  // a pixel square's farthest point from its centre (a little more)
constexpr double kMaxTurn = 2.2;     // radians a point's geometry chain may turn, end to end
constexpr double kDuplicate = 0.1;   // a segment this near a chain all along is a copy of it
constexpr double kSpacing = 1.5;     // points at least this dense along the boundaries, in samples (tile points lie up to sqrt 2 apart)
constexpr double kMinSpacing = 0.9;  // and, along smooth stretches, no denser (a chain spans a few samples)
constexpr double kCornerCos = 0.87;  // a vertex turning more than 30 degrees is a corner, always kept
constexpr double kMargin = 2.0;      // points this far outside the image are still fitted
constexpr double kMinContrast = 4.0;  // edges fainter than this many noise deviations are not fitted
constexpr int kMinPixels = 6;
constexpr double kSeenPure = 0.9;     // a pixel this much one colour shows it nearly pure
constexpr double kSettled = 0.002;   // a point whose chain moved less is not searched again
// A move lowering the loss by no more than this many times a pixel's squared compression
// error (over the channels) is none: compression's errors are alike in neighbouring
// pixels, so a fit follows them (edges detected in JPEG moved 0.041 -> 0.053 px off).
constexpr double kSignificance = 4.0;
// Nor is a move whose best fit still misfits by more than this many times the pixels'
// errors (RMS): two flat colours do not hold there (a corner the chain rounds, a third
// colour, shading), and following them moved detected corners up to 0.3 px off.
constexpr double kValid = 5.0;

struct Vec {
    double x, y;
};
Vec sub(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y; }

// True when p lies within kReach of the chain and beside it rather than past its ends,
// where the boundary, no longer the chain's, bends away from the chain's continuation.
bool beside(Point p, const Point* chain, int count) {
    double best = 1e300;
    bool past_end = false;
    for (int k = 0; k + 1 < count; ++k) {
        const Vec ab = sub(chain[k + 1], chain[k]), ap = sub(p, chain[k]);
        const double len2 = dot(ab, ab);
        const double raw = len2 > 0 ? dot(ap, ab) / len2 : 0.0, s = std::clamp(raw, 0.0, 1.0);
        const Vec off{ap.x - s * ab.x, ap.y - s * ab.y};
        const double d2 = dot(off, off);
        if (d2 < best) best = d2, past_end = (k == 0 && raw < 0) || (k + 2 == count && raw > 1);
    }
    return best <= kReach * kReach && !past_end;
}

// The geometry chain [first, last] around point `middle`, shortened (from alternate ends,
// points nearest the middle kept) until it turns by at most kMaxTurn from end to end: past
// that, its straight continuations would cross, and its side polygon with them (a small
// loop).
template <class PointAt>
void limit_turning(const PointAt& point, int middle, int& first, int& last) {
    const auto turn_at = [&](int k) {
        const Vec u = sub(point(k), point(k - 1)), v = sub(point(k + 1), point(k));
        return std::atan2(u.x * v.y - u.y * v.x, dot(u, v));
    };
    int a = middle, b = middle;
    double turned = 0;
    for (bool grew = true; grew;) {
        grew = false;
        if (b < last) {  // b + 1 joins: b becomes an inner vertex
            const double t = b > a ? turned + turn_at(b) : turned;
            if (std::abs(t) <= kMaxTurn) turned = t, ++b, grew = true;
        }
        if (a > first) {
            const double t = b > a ? turned + turn_at(a) : turned;
            if (std::abs(t) <= kMaxTurn) turned = t, --a, grew = true;
        }
    }
    first = a, last = b;
}

// The polylines cut at every junction (a vertex where another polyline ends, or that
// several share: a T drawn as a line and an arm ending on it, a figure 8), so that each
// junction is an end of all its arms. A loop through one opens there, and one through a
// single junction is cut at its middle too, so that no piece is closed: its two halves
// meet at a vertex that moves as a junction of two arms.
std::vector<Polyline> split_at_junctions(const std::vector<Polyline>& lines) {
    std::map<std::pair<double, double>, int> owner;  // a vertex's polyline, or -1: several
    std::set<std::pair<double, double>> junctions;
    for (int l = 0; l < int(lines.size()); ++l) {
        const Polyline& line = lines[std::size_t(l)];
        if (line.size() >= 2 && !is_closed(line)) {
            junctions.emplace(line.front().x, line.front().y);
            junctions.emplace(line.back().x, line.back().y);
        }
        for (const Point& p : line) {
            const auto [it, fresh] = owner.emplace(std::make_pair(p.x, p.y), l);
            if (!fresh && it->second != l) junctions.insert(it->first);
        }
    }
    const auto junction = [&](Point p) { return junctions.count({p.x, p.y}) > 0; };
    std::vector<Polyline> out;
    for (const Polyline& line : lines) {
        Polyline walk = line;
        if (is_closed(line)) {  // start the loop at a junction on it, if it has one
            std::size_t k = 0;
            while (k + 1 < line.size() && !junction(line[k])) ++k;
            if (k + 1 == line.size()) {
                out.push_back(line);
                continue;
            }
            walk.assign(line.begin() + std::ptrdiff_t(k), line.end() - 1);
            walk.insert(walk.end(), line.begin(), line.begin() + std::ptrdiff_t(k) + 1);
        }
        Polyline piece;
        for (std::size_t k = 0; k < walk.size(); ++k) {
            piece.push_back(walk[k]);
            if (k > 0 && k + 1 < walk.size() && junction(walk[k])) {
                out.push_back(std::move(piece));
                piece = Polyline{walk[k]};
            }
        }
        if (is_closed(piece) && piece.size() >= 3) {  // a loop through one junction
            const std::size_t middle = piece.size() / 2;
            out.emplace_back(piece.begin(), piece.begin() + std::ptrdiff_t(middle) + 1);
            piece.erase(piece.begin(), piece.begin() + std::ptrdiff_t(middle));
        }
        out.push_back(std::move(piece));
    }
    return out;
}

// The vertices kept of a polyline: its ends and corners, and along smooth stretches the
// next vertex at least kMinSpacing on (densely sampled curves would leave a point's chain
// too short to see the pixels around it).
Polyline thinned(const Polyline& line) {
    if (line.size() < 3) return line;
    Polyline out{line.front()};
    double since = 0;  // arc length since the last kept vertex
    for (std::size_t k = 1; k + 1 < line.size(); ++k) {
        const Vec in = sub(line[k], line[k - 1]), on = sub(line[k + 1], line[k]);
        since += std::hypot(in.x, in.y);
        const double lengths = std::hypot(in.x, in.y) * std::hypot(on.x, on.y);
        const bool corner = lengths > 0 && dot(in, on) < kCornerCos * lengths;
        if (corner || since >= kMinSpacing) {
            out.push_back(line[k]);
            since = 0;
        }
    }
    out.push_back(line.back());
    return out;
}

// The boundaries split at junctions, thinned, and with points at most kSpacing apart where
// they pass near the image, so that every stretch of boundary has a point of its own to move.
std::vector<Polyline> resampled(const std::vector<Polyline>& given, int width, int height) {
    const double lo_x = -kMargin, lo_y = -kMargin, hi_x = width - 1 + kMargin, hi_y = height - 1 + kMargin;
    std::vector<Polyline> out;
    for (const Polyline& piece : split_at_junctions(given)) {
        const Polyline line = thinned(piece);
        Polyline dense;
        for (std::size_t k = 0; k < line.size(); ++k) {
            if (k > 0) {
                const Point a = line[k - 1], b = line[k];
                // The part of the segment inside the expanded image (Liang-Barsky).
                double t0 = 0, t1 = 1;
                const double d[2] = {b.x - a.x, b.y - a.y}, lo[2] = {lo_x, lo_y}, hi[2] = {hi_x, hi_y},
                             o[2] = {a.x, a.y};
                for (int axis = 0; axis < 2 && t0 <= t1; ++axis) {
                    if (d[axis] == 0) {
                        if (o[axis] < lo[axis] || o[axis] > hi[axis]) t1 = -1;
                        continue;
                    }
                    double e0 = (lo[axis] - o[axis]) / d[axis], e1 = (hi[axis] - o[axis]) / d[axis];
                    if (e0 > e1) std::swap(e0, e1);
                    t0 = std::max(t0, e0);
                    t1 = std::min(t1, e1);
                }
                const double length = std::hypot(d[0], d[1]);
                if (t0 < t1 && (t1 - t0) * length > kSpacing) {
                    const int pieces = int(std::ceil((t1 - t0) * length / kSpacing));
                    for (int j = 0; j <= pieces; ++j) {
                        const double t = t0 + (t1 - t0) * j / pieces;
                        if (t > 0 && t < 1) dense.push_back(Point{a.x + t * d[0], a.y + t * d[1]});
                    }
                }
            }
            dense.push_back(line[k]);
        }
        out.push_back(std::move(dense));
    }
    return out;
}

// One boundary point a sweep fits: point `index` of polyline `line`.
struct FitPoint {
    int line, index;
};

struct PointFit {
    bool ok = false;
    double loss = 0;  // at the point's current place
    int pixels = 0;
    double shift = 0;  // the best move along the normal
    Vec normal{0, 0};
};

class Refiner {
public:
    // The noise and each pixel's compression error as the detector estimates them (steps
    // below `contrast` do not count); the loss turns linear beyond 3 noise deviations, and
    // never below an 8-bit step.
    Refiner(const pixel_error::Pixels& pixels, const RefineOptions& options, double contrast)
        : px_(pixels), w_(pixels.width()), h_(pixels.height()), c_(pixels.channels()), opt_(options) {
        const std::vector<float> rms = pixel_error::plane_rms(pixels, 0, c_, options.threads);
        noise_ = pixel_error::estimate_noise(rms, c_);
        delta_ = std::max(3.0 * noise_ * std::sqrt(double(c_)), 1.0 / 255.0);
        compression_ = pixel_error::compression_error(pixels, rms, noise_, contrast, options.threads);
    }

    double noise() const { return noise_; }
    // Whether the pixel under p errs, noise and compression together, by no more than
    // curves::kMaxError (as the detector judges it).
    bool clean(Point p) const {
        const int x = std::clamp(int(std::lround(p.x)), 0, w_ - 1), y = std::clamp(int(std::lround(p.y)), 0, h_ - 1);
        return std::hypot(noise_, double(compression_[std::size_t(y) * w_ + x])) <= curves::kMaxError;
    }

    // Fits every point of `lines` in place; search: also the best move along the normal.
    std::vector<PointFit> fit(const std::vector<Polyline>& lines, const std::vector<FitPoint>& points,
                              const std::vector<Polyline>& origin, const std::vector<char>& search) const {
        const SegmentGrid grid(lines, w_, h_, kMargin);
        std::vector<PointFit> fits(points.size());
        parallel_for(0, points.size(), opt_.threads, 16, [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) fits[k] = fit_point(lines, grid, points[k], origin, search[k] != 0);
        });
        return fits;
    }

private:
    PointFit fit_point(const std::vector<Polyline>& lines, const SegmentGrid& grid, const FitPoint& fp,
                       const std::vector<Polyline>& origin, bool search) const {
        const Polyline& line = lines[std::size_t(fp.line)];
        const bool closed = is_closed(line);
        const int n = int(line.size()) - (closed ? 1 : 0);  // distinct points
        // The local chain: up to kChainHalf neighbours each way (around a loop, or to the
        // ends), whose pixels are fitted; the geometry goes kGeometryExtra points further,
        // so that those pixels' areas follow the boundary where it bends.
        if (closed && n < 2 * kChainHalf + 2) return PointFit{};  // a loop too small for a chain of its own
        const int half = closed ? std::min(kChainHalf + kGeometryExtra, (n - 2) / 2) : kChainHalf + kGeometryExtra;
        const auto span = [&](int reach_points, int& a, int& b) {
            a = fp.index - reach_points, b = fp.index + reach_points;
            if (!closed) a = std::max(a, 0), b = std::min(b, n - 1);
        };
        const auto point = [&](int k) { return line[std::size_t(((k % n) + n) % n)]; };
        int first, last, geometry_first, geometry_last;
        span(half, geometry_first, geometry_last);
        limit_turning(point, fp.index, geometry_first, geometry_last);
        span(kChainHalf, first, last);
        first = std::max(first, geometry_first), last = std::min(last, geometry_last);
        const auto segment_of = [&](int k) { return closed ? ((k % n) + n) % n : k; };
        std::array<Point, kMaxChain> chain, geometry;
        int count = 0, geometry_count = 0;
        for (int k = first; k <= last; ++k) chain[std::size_t(count++)] = point(k);
        for (int k = geometry_first; k <= geometry_last; ++k) geometry[std::size_t(geometry_count++)] = point(k);
        if (count < 2) return PointFit{};
        const Point prev = point(std::max(fp.index - 1, closed ? fp.index - 1 : 0));
        const Point next = point(std::min(fp.index + 1, closed ? fp.index + 1 : n - 1));
        const double len = std::hypot(next.x - prev.x, next.y - prev.y);
        if (!(len > 1e-9)) return PointFit{};
        PointFit out;
        out.normal = Vec{-(next.y - prev.y) / len, (next.x - prev.x) / len};

        // The pixels: near the chain, and crossed by no other boundary.
        std::array<Point, kMaxPixels> centres;
        std::array<const float*, kMaxPixels> values;
        int pixels = 0;
        double chance = 0;  // the pixels' squared compression errors, summed
        double bx0 = chain[0].x, bx1 = bx0, by0 = chain[0].y, by1 = by0;
        for (int k = 1; k < count; ++k) {
            bx0 = std::min(bx0, chain[std::size_t(k)].x);
            bx1 = std::max(bx1, chain[std::size_t(k)].x);
            by0 = std::min(by0, chain[std::size_t(k)].y);
            by1 = std::max(by1, chain[std::size_t(k)].y);
        }
        // Clamped in floating point first: a chain may reach far off the image.
        const auto first_pixel = [](double v, int size) { return int(std::ceil(std::clamp(v - kReach, 0.0, double(size)))); };
        const auto last_pixel = [](double v, int size) { return int(std::floor(std::clamp(v + kReach, -1.0, double(size - 1)))); };
        const int x0 = first_pixel(bx0, w_), x1 = last_pixel(bx1, w_);
        const int y0 = first_pixel(by0, h_), y1 = last_pixel(by1, h_);
        // The chain's own boundary goes on past its ends (between the same two colours):
        // only other boundaries, and this one where it comes back, mix in a third.
        // So is a copy of it in another polyline (the side two shapes of a drawing share).
        const auto on_geometry = [&](Point p) {
            for (int k = 0; k + 1 < geometry_count; ++k)
                if (segment_distance(p, geometry[std::size_t(k)], geometry[std::size_t(k) + 1]) < kDuplicate)
                    return true;
            return false;
        };
        const auto own = [&](int l, int s, Point a, Point b) {
            if (l == fp.line)
                for (int k = geometry_first - 1; k <= geometry_last; ++k)
                    if (segment_of(k) == s) return true;
            return on_geometry(a) && on_geometry(b);
        };
        for (int y = y0; y <= y1 && pixels < kMaxPixels; ++y)
            for (int x = x0; x <= x1 && pixels < kMaxPixels; ++x) {
                const Point c{double(x), double(y)};
                if (!beside(c, chain.data(), count) || grid.foreign_near(c, own)) continue;
                centres[std::size_t(pixels)] = c;
                values[std::size_t(pixels)] = px_.at(x, y);
                const double e = compression_[std::size_t(y) * w_ + x];
                chance += e * e;
                ++pixels;
            }
        if (pixels < kMinPixels) return PointFit{};

        // The geometry moved by t along the normal has the side polygon moved so: each
        // pixel's area is the unmoved polygon's in its square moved back. A pixel whose
        // square lies beyond t of the polygon's sides keeps its area (so do all, unmoved).
        const refinement::SidePolygon side = refinement::side_polygon(geometry.data(), geometry_count, kReach);
        std::array<double, kMaxPixels> area, unmoved, clear;  // clear: how far its square is from the sides
        for (int i = 0; i < pixels; ++i) {
            const Point c = centres[std::size_t(i)];
            unmoved[std::size_t(i)] = refinement::covered_area(side, c.x, c.y);
            double d = INFINITY;
            for (int k = 0; k + 1 < geometry_count + 2; ++k)
                d = std::min(d, segment_distance(c, side.corners[std::size_t(k)], side.corners[std::size_t(k) + 1]));
            clear[std::size_t(i)] = d - kHalfDiagonal;
        }
        const auto loss_at = [&](double t, refinement::TwoColourFit* fit_out = nullptr) {
            for (int i = 0; i < pixels; ++i) {
                const Point c = centres[std::size_t(i)];
                area[std::size_t(i)] = t == 0.0 || clear[std::size_t(i)] > std::abs(t)
                                           ? unmoved[std::size_t(i)]
                                           : refinement::covered_area(side, c.x - t * out.normal.x, c.y - t * out.normal.y);
            }
            const refinement::TwoColourFit f = refinement::fit_two_colours(area.data(), values.data(), pixels, c_, delta_);
            if (fit_out) *fit_out = f;
            return f.ok ? f.loss : 1e300;
        };
        refinement::TwoColourFit here;
        out.loss = loss_at(0, &here);
        // No edge to read here: too faint against the noise, or the areas cannot part the colours.
        if (!here.ok || here.contrast < kMinContrast * std::max(noise_, pixel_error::kQuantisation) * std::sqrt(double(c_)))
            return PointFit{};
        out.ok = true;
        out.pixels = pixels;
        if (!search) return out;
        // Both colours seen nearly pure, or the fit cannot place the boundary: where one
        // side holds only mixtures (a thin stroke, its far side's pixels left out), moving
        // the boundary and that side's colour together explains them alike.
        const auto [least, most] = std::minmax_element(area.begin(), area.begin() + pixels);
        if (*least > 1 - kSeenPure || *most < kSeenPure) return out;

        // The moves keeping the point within max_shift of where it started.
        const Point o = origin[std::size_t(fp.line)][std::size_t(fp.index)];
        const Vec disp = sub(line[std::size_t(fp.index)], o);
        const double dn = dot(disp, out.normal);
        const double disc = dn * dn - dot(disp, disp) + opt_.max_shift * opt_.max_shift;
        if (disc <= 0) return out;
        const double lo = -dn - std::sqrt(disc), hi = -dn + std::sqrt(disc);
        // Coarse steps of 1/8, then halving around the best, then a parabola through the
        // last three.
        double best_t = 0, best = out.loss;
        for (double t = std::ceil(lo * 8) / 8; t <= hi; t += 0.125) {
            const double l = loss_at(t);
            if (l < best) best = l, best_t = t;
        }
        double step = 0.0625;
        for (int round = 0; round < 4; ++round, step *= 0.5) {
            const double left = best_t - step, right = best_t + step;
            const double ll = left >= lo ? loss_at(left) : 1e300, lr = right <= hi ? loss_at(right) : 1e300;
            if (round == 3 && ll < 1e300 && lr < 1e300) {
                const double curve = ll - 2 * best + lr;
                if (curve > 0) {
                    const double t = std::clamp(best_t + 0.5 * step * (ll - lr) / curve, std::max(lo, left),
                                                std::min(hi, right));
                    const double l = loss_at(t);
                    if (l < best) best = l, best_t = t;
                }
            }
            if (ll < best) best = ll, best_t = left;
            if (lr < best) best = lr, best_t = right;
        }
        // A move must lower the loss by more than compression's errors could alone, and
        // leave a misfit the pixels' errors explain.
        const double error = std::max(noise_, pixel_error::kQuantisation);
        const bool gains = out.loss - best > kSignificance * c_ * chance / pixels;
        const bool explained = best <= kValid * kValid * c_ * (pixels * error * error + chance);
        out.shift = gains && explained ? best_t : 0.0;
        return out;
    }

    const pixel_error::Pixels& px_;
    int w_, h_, c_;
    RefineOptions opt_;
    double noise_, delta_;
    std::vector<float> compression_;  // each pixel's compression error (pixel_error::compression_error)
};

// The pooled misfit of a set of fits: sqrt(sum of losses / pixels).
double pooled(const std::vector<PointFit>& fits) {
    double loss = 0, pixels = 0;
    for (const PointFit& f : fits)
        if (f.ok) loss += f.loss, pixels += f.pixels;
    return pixels > 0 ? std::sqrt(loss / pixels) : 0.0;
}

// Each point's fitted move along its normal, averaged with its neighbours' along the
// polyline (weights falling off over the chain): one point's fit says where its chain
// lies, so neighbouring points move together rather than each by its own noisy fit.
std::vector<Vec> smoothed_moves(const std::vector<Polyline>& lines, const std::vector<FitPoint>& points,
                                const std::map<std::pair<int, int>, int>& fitted, const std::vector<PointFit>& fits) {
    std::vector<Vec> moves(points.size(), Vec{0, 0});
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (!fits[k].ok) continue;
        const Polyline& line = lines[std::size_t(points[k].line)];
        const bool closed = is_closed(line);
        const int n = int(line.size()) - (closed ? 1 : 0);
        double wx = 0, wy = 0, total = 0;
        for (int j = -kChainHalf; j <= kChainHalf; ++j) {
            int index = points[k].index + j;
            if (closed) index = ((index % n) + n) % n;
            const auto it = fitted.find({points[k].line, index});
            if (it == fitted.end() || !fits[std::size_t(it->second)].ok) continue;
            const PointFit& f = fits[std::size_t(it->second)];
            const double w = kChainHalf + 1 - std::abs(j);
            wx += w * f.shift * f.normal.x;
            wy += w * f.shift * f.normal.y;
            total += w;
        }
        moves[k] = Vec{wx / total, wy / total};
    }
    return moves;
}

// The points to search again after a sweep moved the boundaries from `before` to `after`:
// those with a point of their geometry chain moved by more than kSettled. The others stay
// where they are (their misfit is still taken): they barely moved, so their last search
// found them in place.
std::vector<char> unsettled(const std::vector<Polyline>& before, const std::vector<Polyline>& after,
                            const std::vector<FitPoint>& points) {
    std::vector<char> out(points.size(), 0);
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Polyline &a = before[std::size_t(points[k].line)], &b = after[std::size_t(points[k].line)];
        const bool closed = is_closed(a);
        const int n = int(a.size()) - (closed ? 1 : 0);
        for (int j = -(kChainHalf + kGeometryExtra); j <= kChainHalf + kGeometryExtra && !out[k]; ++j) {
            int i = points[k].index + j;
            if (closed) i = ((i % n) + n) % n;
            else if (i < 0 || i >= n) continue;
            const Vec d = sub(b[std::size_t(i)], a[std::size_t(i)]);
            out[k] = std::hypot(d.x, d.y) > kSettled;
        }
    }
    return out;
}

// Ends of open polylines, grouped where they coincide (junctions); each arm is the
// neighbouring point of one polyline meeting there.
struct EndGroup {
    std::vector<std::pair<int, int>> ends;  // (line, index of the end)
    std::vector<int> arms;                  // into the fitted points, or -1
};

std::vector<EndGroup> end_groups(const std::vector<Polyline>& lines, const std::map<std::pair<int, int>, int>& fitted) {
    std::map<std::pair<double, double>, int> where;
    std::vector<EndGroup> groups;
    for (int l = 0; l < int(lines.size()); ++l) {
        const Polyline& line = lines[std::size_t(l)];
        if (line.size() < 2 || is_closed(line)) continue;
        for (const int end : {0, int(line.size()) - 1}) {
            const Point p = line[std::size_t(end)];
            auto [it, fresh] = where.emplace(std::make_pair(p.x, p.y), int(groups.size()));
            if (fresh) groups.emplace_back();
            EndGroup& g = groups[std::size_t(it->second)];
            g.ends.emplace_back(l, end);
            const auto arm = fitted.find({l, end == 0 ? 1 : end - 1});
            g.arms.push_back(arm == fitted.end() ? -1 : arm->second);
        }
    }
    return groups;
}

void check_inputs(int width, int height, int channels, const RefineOptions& options) {
    if (width < 1 || height < 1 || channels < 1)
        throw Error("refine needs pixels of at least 1 x 1 x 1, got " + std::to_string(width) + " x " +
                    std::to_string(height) + " x " + std::to_string(channels));
    if (!(options.max_shift > 0 && options.max_shift <= 4))
        throw Error("refine max_shift must be in (0, 4] samples, got " + std::to_string(options.max_shift));
    if (options.iterations < 1 || options.iterations > 100)
        throw Error("refine iterations must be 1 to 100, got " + std::to_string(options.iterations));
}

}  // namespace

void refine_boundaries(std::vector<Polyline>& out, const std::vector<Polyline>& boundaries, const float* pixels,
                       int width, int height, int channels, const RefineOptions& options, RefineReport* report) {
    check_inputs(width, height, channels, options);
    detail::check_finite_pixels(pixels, std::size_t(width), std::size_t(height), std::size_t(channels), "refine");
    for (const Polyline& line : boundaries)
        for (const Point& p : line)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > kMaxCoordinate ||
                std::abs(p.y) > kMaxCoordinate)
                throw Error("refine: boundary points must be finite and within " + max_coordinate_text() +
                            " of the image");
    const std::vector<Polyline> origin = resampled(boundaries, width, height);
    std::vector<Polyline> lines = origin;

    // The points to fit: every point of a polyline near the image but its ends, which follow
    // the arms meeting there.
    std::vector<FitPoint> points;
    std::map<std::pair<int, int>, int> fitted;
    for (int l = 0; l < int(lines.size()); ++l) {
        const Polyline& line = lines[std::size_t(l)];
        const bool closed = is_closed(line);
        const int first = closed ? 0 : 1, last = int(line.size()) - 2;
        for (int k = first; k <= last; ++k) {
            const Point p = line[std::size_t(k)];
            if (p.x < -kMargin || p.y < -kMargin || p.x > width - 1 + kMargin || p.y > height - 1 + kMargin) continue;
            fitted[{l, k}] = int(points.size());
            points.push_back({l, k});
        }
    }
    const std::vector<EndGroup> groups = end_groups(lines, fitted);

    // Colours weighed as the detector weighs them to place boundaries: JPEG's chroma must
    // not pull edges either.
    const pixel_error::WeighedPixels weighed(pixels, width, height, channels, DetectOptions{}.contrast, options.threads,
                                             true);
    const Refiner refiner(weighed.pixels(), options, DetectOptions{}.contrast);
    RefineReport rep;
    rep.noise = refiner.noise();
    std::vector<PointFit> fits = refiner.fit(lines, points, origin, std::vector<char>(points.size(), 1));
    rep.error_before = pooled(fits);
    double error = rep.error_before;
    const auto clamp_shift = [&](Point& p, const Point& o) {
        const Vec d = sub(p, o);
        const double len = std::hypot(d.x, d.y);
        if (len > options.max_shift) p = Point{o.x + d.x * options.max_shift / len, o.y + d.y * options.max_shift / len};
    };
    double damping = 1;  // the share of the fitted moves taken
    for (int sweep = 0; sweep < options.iterations; ++sweep) {
        std::vector<Polyline> next = lines;
        const std::vector<Vec> moves = smoothed_moves(lines, points, fitted, fits);
        for (std::size_t k = 0; k < points.size(); ++k) {
            Point& p = next[std::size_t(points[k].line)][std::size_t(points[k].index)];
            p = Point{p.x + damping * moves[k].x, p.y + damping * moves[k].y};
            clamp_shift(p, origin[std::size_t(points[k].line)][std::size_t(points[k].index)]);
        }
        // An end moves by the least-squares displacement agreeing with its arms' moves along
        // their normals; on the image's edge it slides along the edge.
        for (const EndGroup& g : groups) {
            double m00 = 1e-3, m01 = 0, m11 = 1e-3, r0 = 0, r1 = 0;
            for (const int arm : g.arms) {
                if (arm < 0 || !fits[std::size_t(arm)].ok) continue;
                const PointFit& f = fits[std::size_t(arm)];
                m00 += f.normal.x * f.normal.x, m01 += f.normal.x * f.normal.y, m11 += f.normal.y * f.normal.y;
                r0 += damping * f.shift * f.normal.x, r1 += damping * f.shift * f.normal.y;
            }
            const double det = m00 * m11 - m01 * m01;
            double dx = (m11 * r0 - m01 * r1) / det, dy = (m00 * r1 - m01 * r0) / det;
            const Point o = origin[std::size_t(g.ends[0].first)][std::size_t(g.ends[0].second)];
            const Point here = lines[std::size_t(g.ends[0].first)][std::size_t(g.ends[0].second)];
            if (here.x <= -0.5 || here.x >= width - 0.5) dx = 0;
            if (here.y <= -0.5 || here.y >= height - 0.5) dy = 0;
            Point p{here.x + dx, here.y + dy};
            clamp_shift(p, o);
            for (const auto& [l, k] : g.ends) next[std::size_t(l)][std::size_t(k)] = p;
        }
        for (std::size_t l = 0; l < next.size(); ++l)
            if (is_closed(origin[l])) next[l].back() = next[l].front();  // loops stay closed
        if (next == lines) break;  // nothing moves: settled
        std::vector<PointFit> next_fits =
            refiner.fit(next, points, origin, sweep + 1 < options.iterations ? unsettled(lines, next, points)
                                                                               : std::vector<char>(points.size(), 0));
        const double next_error = pooled(next_fits);
        if (!(next_error < error)) {
            // No better: the moves overshot together; take half of them from now on (at
            // most three times, then stop).
            if (damping < 0.2) break;
            damping *= 0.5;
            --sweep;
            continue;
        }
        lines = std::move(next);
        fits = std::move(next_fits);
        error = next_error;
        ++rep.sweeps;
    }
    rep.error_after = error;
    double total = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Vec d = sub(lines[std::size_t(points[k].line)][std::size_t(points[k].index)],
                          origin[std::size_t(points[k].line)][std::size_t(points[k].index)]);
        const double shift = std::hypot(d.x, d.y);
        ++rep.points;
        if (shift > 1e-6) ++rep.moved;
        total += shift;
        rep.largest_shift = std::max(rep.largest_shift, shift);
    }
    rep.mean_shift = rep.points ? total / rep.points : 0.0;
    // The refined points, as detection's, are a polygon whose areas match the pixels: in
    // clean pixels, the curve through them (the ends and junctions stay).
    std::set<std::pair<double, double>> ends;
    for (const EndGroup& g : groups) {
        const Point p = lines[std::size_t(g.ends[0].first)][std::size_t(g.ends[0].second)];
        ends.emplace(p.x, p.y);
    }
    for (Polyline& line : lines)
        line = curves::through_curve(line, [&](Point p) { return ends.count({p.x, p.y}) > 0 || !refiner.clean(p); });
    out = std::move(lines);
    if (report) *report = rep;
}

std::vector<Polyline> refine_boundaries(const std::vector<Polyline>& boundaries, const float* pixels, int width,
                                        int height, int channels, const RefineOptions& options,
                                        RefineReport* report) {
    std::vector<Polyline> out;
    refine_boundaries(out, boundaries, pixels, width, height, channels, options, report);
    return out;
}

namespace {

// The largest difference between img's display at scale 1 (the one make solves for) and
// the pixels.
double shown_error(const Image& img, const Image& pixels, const MakeOptions& make_options) {
    RenderOptions opt;
    opt.supersample = make_options.supersample;
    opt.filter = make_options.filter;
    opt.threads = make_options.threads;
    std::vector<float> shown(pixels.sample_count() * std::size_t(pixels.channels()));
    render(shown.data(), img, opt, RenderRoi{0, 0, img.width(), img.height()});
    double worst = 0;
    for (std::size_t i = 0; i < shown.size(); ++i)
        worst = std::max(worst, std::abs(double(shown[i]) - double(pixels.samples()[i])));
    return worst;
}

}  // namespace

void refine(Image& dst, const Image& img, const Image& pixels, const RefineOptions& options, MakeOptions make_options,
            RefineReport* report) {
    if (pixels.width() != img.width() || pixels.height() != img.height() || pixels.channels() != img.channels())
        throw Error("refine needs the pixels the image was made from: the image is " + std::to_string(img.width()) +
                    " x " + std::to_string(img.height()) + " x " + std::to_string(img.channels()) +
                    ", the pixels " + std::to_string(pixels.width()) + " x " + std::to_string(pixels.height()) +
                    " x " + std::to_string(pixels.channels()));
    RefineReport rep;
    const std::vector<Polyline> refined = refine_boundaries(boundary_polylines(img), pixels.samples(), pixels.width(),
                                                            pixels.height(), pixels.channels(), options, &rep);
    RasterizeOptions raster;
    raster.point_bits = img.point_bits();
    raster.threads = options.threads;
    Rasterized codes = rasterize(refined, img.width(), img.height(), raster);
    const float* p = pixels.samples();
    Image target(pixels.width(), pixels.height(), pixels.channels(),
                 std::vector<float>(p, p + pixels.sample_count() * std::size_t(pixels.channels())), std::move(codes.codes));
    make_options.model = img.model();
    MakeReport made;
    Image remade;  // not dst yet: dst may be img
    make(remade, target, make_options, &made);
    made.raster = codes.report;
    remade.set_channel_names(img.channel_names());
    // Refined boundaries that leave make's system near singular (slivers of regions)
    // must not show the pixels worse than the image did: it is returned as it was.
    rep.kept = made.converged || shown_error(remade, pixels, make_options) <= shown_error(img, pixels, make_options);
    if (rep.kept) dst = std::move(remade);
    else if (&dst != &img) dst = img;
    rep.make = std::move(made);
    if (report) *report = std::move(rep);
}

Image refine(const Image& img, const Image& pixels, const RefineOptions& options, const MakeOptions& make_options,
             RefineReport* report) {
    Image out;
    refine(out, img, pixels, options, make_options, report);
    return out;
}

}  // namespace bixels
