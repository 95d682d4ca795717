// Independent geometry for the C++ boundary tests: which sample edges a set of polylines
// separates (plain segment intersection and point-in-polygon, not the library's lattice
// walk), and what codes say, decoded here from the spec's formula for any number of point
// bits p (spec sections 2, 2a and 3), not by bixels::Code.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <ostream>
#include <utility>
#include <vector>

#include "bixels/code_grid.hpp"  // read value by value (CodeGrid::value), never decoded
#include "bixels/polyline.hpp"

namespace oracle {

using bixels::Point;
using bixels::Polyline;

// Cut sample edges of a w x h image: v[y * w + x] for the edge (x, y)-(x, y + 1) (y < h - 1),
// h[y * w + x] for (x, y)-(x + 1, y) (x < w - 1). Edges that would leave the image are false.
struct Cuts {
    int w = 0, h = 0;
    std::vector<char> v, hz;
    Cuts(int width, int height)
        : w(width), h(height), v(std::size_t(width) * height, 0), hz(std::size_t(width) * height, 0) {}
    bool v_cut(int x, int y) const { return v[std::size_t(y) * w + x] != 0; }
    bool h_cut(int x, int y) const { return hz[std::size_t(y) * w + x] != 0; }
    long long count() const {
        return std::count(v.begin(), v.end(), 1) + std::count(hz.begin(), hz.end(), 1);
    }
    bool operator==(const Cuts& o) const { return w == o.w && h == o.h && v == o.v && hz == o.hz; }
};

// Codes as a file holds them (spec sections 2 and 2a): one value per sample, row-major,
// with p point bits. Read from a CodeGrid value by value (its storage, not its decoding).
struct Codes {
    int w = 0, h = 0, p = 3;
    std::vector<std::uint32_t> values;

    Codes() = default;
    Codes(int width, int height, int point_bits, std::vector<std::uint32_t> v)
        : w(width), h(height), p(point_bits), values(std::move(v)) {}
    // The paper's code bytes (p = 3).
    Codes(const std::vector<std::uint8_t>& bytes, int width, int height)
        : w(width), h(height), p(3), values(bytes.begin(), bytes.end()) {}
    Codes(const bixels::CodeGrid& g)  // NOLINT: implicit, so that tests pass grids as they are
        : w(g.width()), h(g.height()), p(g.point_bits()), values(g.size()) {
        for (std::size_t k = 0; k < values.size(); ++k) values[k] = g.value(k);
    }

    std::uint32_t at(int x, int y) const { return values[std::size_t(y) * w + x]; }
    std::uint32_t& at(int x, int y) { return values[std::size_t(y) * w + x]; }
    bool operator==(const Codes& o) const { return w == o.w && h == o.h && p == o.p && values == o.values; }
    bool operator!=(const Codes& o) const { return !(*this == o); }
};

inline void PrintTo(const Codes& c, std::ostream* os) {
    *os << c.w << " x " << c.h << " codes, p = " << c.p << ":";
    for (std::size_t k = 0; k < c.values.size(); ++k) *os << (k % std::size_t(c.w ? c.w : 1) ? " " : "\n  ") << c.values[k];
}

// The fields of a code with p point bits, by the spec's formula
//   code = V * 2^(2p+1) + H * 2^(2p) + i * 2^p + j,   0 <= i, j < 2^p.
inline std::uint32_t pow2(int e) { return std::uint32_t(1) << e; }
inline bool field_v(std::uint32_t code, int p) { return code / pow2(2 * p + 1) % 2 == 1; }
inline bool field_h(std::uint32_t code, int p) { return code / pow2(2 * p) % 2 == 1; }
inline int field_i(std::uint32_t code, int p) { return int(code / pow2(p) % pow2(p)); }
inline int field_j(std::uint32_t code, int p) { return int(code % pow2(p)); }
inline std::uint32_t compose(bool v, bool h, int i, int j, int p) {
    return std::uint32_t(v) * pow2(2 * p + 1) + std::uint32_t(h) * pow2(2 * p) + std::uint32_t(i) * pow2(p) +
           std::uint32_t(j);
}

// The cuts the codes record: V clear cuts the edge below, H clear the edge right.
inline Cuts cuts_of(const Codes& codes) {
    const int w = codes.w, h = codes.h;
    Cuts c(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t b = codes.at(x, y);
            if (y + 1 < h && !field_v(b, codes.p)) c.v[std::size_t(y) * w + x] = 1;
            if (x + 1 < w && !field_h(b, codes.p)) c.hz[std::size_t(y) * w + x] = 1;
        }
    return c;
}

// Cut sides of tile (tx, ty): AB = H of (x, y), BC = V of (x + 1, y), CD = H of (x, y + 1),
// DA = V of (x, y).
inline int tile_cut_count(const Cuts& c, int tx, int ty) {
    return c.h_cut(tx, ty) + c.v_cut(tx + 1, ty) + c.h_cut(tx, ty + 1) + c.v_cut(tx, ty);
}

// Tile (tx, ty)'s boundary point in sample coordinates from the point bits of its A corner:
// (i + 0.5) / 2^p, (j + 0.5) / 2^p.
inline Point boundary_point(const Codes& codes, int tx, int ty) {
    const std::uint32_t b = codes.at(tx, ty);
    const double steps = double(pow2(codes.p));
    return {tx + (field_i(b, codes.p) + 0.5) / steps, ty + (field_j(b, codes.p) + 0.5) / steps};
}

// The writers' form of every code (spec section 2): V of the last row and H of the last
// column set; point bits zero on the last row and column and on tiles with no cut side.
inline Codes canonical(const Codes& codes) {
    const int w = codes.w, h = codes.h, p = codes.p;
    Codes out = codes;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint32_t& b = out.at(x, y);
            b = compose(field_v(b, p) || y == h - 1, field_h(b, p) || x == w - 1, field_i(b, p), field_j(b, p), p);
        }
    const Cuts c = cuts_of(out);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool tile = x < w - 1 && y < h - 1;
            std::uint32_t& b = out.at(x, y);
            if (!tile || tile_cut_count(c, x, y) == 0) b = compose(field_v(b, p), field_h(b, p), 0, 0, p);
        }
    return out;
}

inline double orient(Point a, Point b, Point c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Proper crossings of the segment pq by the polyline.
inline int crossings(const Polyline& line, Point p, Point q) {
    int n = 0;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const Point a = line[k], b = line[k + 1];
        const double o1 = orient(a, b, p), o2 = orient(a, b, q), o3 = orient(p, q, a), o4 = orient(p, q, b);
        n += (o1 * o2 < 0) && (o3 * o4 < 0);
    }
    return n;
}

// Even-odd point in polygon, by a ray towards +x.
inline bool inside(const Polyline& loop, Point p) {
    bool in = false;
    for (std::size_t k = 0; k + 1 < loop.size(); ++k) {
        const Point a = loop[k], b = loop[k + 1];
        if (a.y == b.y) continue;
        if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
    }
    return in;
}

inline bool closed(const Polyline& p) { return p.size() >= 3 && p.front() == p.back(); }

// The edges the boundaries separate: an open polyline every edge it crosses; a closed loop
// those whose two samples lie on different sides of it.
inline Cuts separated(const std::vector<Polyline>& lines, int w, int h) {
    Cuts c(w, h);
    for (const Polyline& line : lines) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Point s{double(x), double(y)};
                const bool cl = closed(line);
                if (y + 1 < h) {
                    const Point t{double(x), double(y + 1)};
                    if (cl ? inside(line, s) != inside(line, t) : crossings(line, s, t) > 0)
                        c.v[std::size_t(y) * w + x] = 1;
                }
                if (x + 1 < w) {
                    const Point t{double(x + 1), double(y)};
                    if (cl ? inside(line, s) != inside(line, t) : crossings(line, s, t) > 0)
                        c.hz[std::size_t(y) * w + x] = 1;
                }
            }
    }
    return c;
}

inline double distance_to_segment(Point p, Point a, Point b) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

using Segments = std::vector<std::pair<Point, Point>>;

inline double distance_to(Point p, const Segments& segs) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& s : segs) d = std::min(d, distance_to_segment(p, s.first, s.second));
    return d;
}

// distance_to, the same numbers faster: the segments are listed in every unit cell their
// bounding box, grown by one, meets; a point's own cell then holds every segment within 1 of
// it, and farther points are measured against all segments.
class SegmentIndex {
public:
    explicit SegmentIndex(const Segments& segs) : segs_(segs) {
        if (segs.empty()) return;
        double x0 = segs[0].first.x, y0 = segs[0].first.y, x1 = x0, y1 = y0;
        for (const auto& s : segs)
            for (const Point& q : {s.first, s.second}) {
                x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
            }
        ox_ = std::floor(x0) - 1, oy_ = std::floor(y0) - 1;
        nx_ = int(std::floor(x1) - ox_) + 2, ny_ = int(std::floor(y1) - oy_) + 2;
        if (double(nx_) * ny_ > 1e6) return;  // too spread out to be worth it: brute force
        cells_.assign(std::size_t(nx_) * ny_, {});
        for (std::size_t k = 0; k < segs.size(); ++k) {
            const auto& s = segs[k];
            const int cx0 = cell(std::min(s.first.x, s.second.x) - 1 - ox_, nx_);
            const int cx1 = cell(std::max(s.first.x, s.second.x) + 1 - ox_, nx_);
            const int cy0 = cell(std::min(s.first.y, s.second.y) - 1 - oy_, ny_);
            const int cy1 = cell(std::max(s.first.y, s.second.y) + 1 - oy_, ny_);
            for (int cy = cy0; cy <= cy1; ++cy)
                for (int cx = cx0; cx <= cx1; ++cx) cells_[std::size_t(cy) * nx_ + cx].push_back(k);
        }
    }

    double distance(Point p) const {
        if (!cells_.empty()) {
            const double fx = p.x - ox_, fy = p.y - oy_;
            if (fx >= 0 && fy >= 0 && fx < nx_ && fy < ny_) {
                double d = std::numeric_limits<double>::infinity();
                for (std::size_t k : cells_[std::size_t(int(fy)) * nx_ + std::size_t(int(fx))])
                    d = std::min(d, distance_to_segment(p, segs_[k].first, segs_[k].second));
                if (d <= 1) return d;
            }
        }
        return distance_to(p, segs_);
    }

private:
    static int cell(double f, int n) { return std::clamp(int(std::floor(f)), 0, n - 1); }

    const Segments& segs_;
    double ox_ = 0, oy_ = 0;
    int nx_ = 0, ny_ = 0;
    std::vector<std::vector<std::size_t>> cells_;
};

// Largest distance from points of `from` (at most `step` apart) to the segments `to`.
inline double directed_distance(const Segments& from, const Segments& to, double step) {
    const SegmentIndex index(to);
    double worst = 0;
    for (const auto& s : from) {
        const double len = std::hypot(s.second.x - s.first.x, s.second.y - s.first.y);
        const int n = std::max(1, int(std::ceil(len / step)));
        for (int k = 0; k <= n; ++k) {
            const double t = double(k) / n;
            const Point p{s.first.x + t * (s.second.x - s.first.x), s.first.y + t * (s.second.y - s.first.y)};
            worst = std::max(worst, index.distance(p));
        }
    }
    return worst;
}

inline double hausdorff(const Segments& a, const Segments& b, double step) {
    return std::max(directed_distance(a, b, step), directed_distance(b, a, step));
}

// The stored boundary as segments (spec section 3): each cut side joins the points of the
// tiles on either side; a cut side on the edge of the tile grid leaves its point
// perpendicular to the side, here drawn to the tile grid's edge.
inline Segments stored_segments(const Codes& codes) {
    const int w = codes.w, h = codes.h;
    const Cuts c = cuts_of(codes);
    const int tx_n = w - 1, ty_n = h - 1;
    Segments out;
    for (int ty = 0; ty < ty_n; ++ty)
        for (int tx = 0; tx < tx_n; ++tx) {
            if (!tile_cut_count(c, tx, ty)) continue;
            const Point p = boundary_point(codes, tx, ty);
            if (c.v_cut(tx + 1, ty))  // BC
                out.push_back({p, tx + 1 < tx_n ? boundary_point(codes, tx + 1, ty) : Point{double(w - 1), p.y}});
            if (c.h_cut(tx, ty + 1))  // CD
                out.push_back({p, ty + 1 < ty_n ? boundary_point(codes, tx, ty + 1) : Point{p.x, double(h - 1)}});
            if (c.h_cut(tx, ty) && ty == 0) out.push_back({p, {p.x, 0.0}});
            if (c.v_cut(tx, ty) && tx == 0) out.push_back({p, {0.0, p.y}});
        }
    return out;
}

// Liang-Barsky: the part of segment ab inside [x0, x1] x [y0, y1], if any.
inline bool clip(Point a, Point b, double x0, double y0, double x1, double y1, Point& p, Point& q) {
    double t0 = 0, t1 = 1;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double pk[4] = {-dx, dx, -dy, dy}, qk[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
    for (int k = 0; k < 4; ++k) {
        if (pk[k] == 0) {
            if (qk[k] < 0) return false;
            continue;
        }
        const double r = qk[k] / pk[k];
        if (pk[k] < 0) t0 = std::max(t0, r);
        else t1 = std::min(t1, r);
    }
    if (!(t0 < t1)) return false;
    p = {a.x + t0 * dx, a.y + t0 * dy};
    q = {a.x + t1 * dx, a.y + t1 * dy};
    return true;
}

// The polylines' segments clipped to the tile grid [0, w - 1] x [0, h - 1].
inline Segments clipped_segments(const std::vector<Polyline>& lines, int w, int h) {
    Segments out;
    for (const Polyline& line : lines)
        for (std::size_t k = 0; k + 1 < line.size(); ++k) {
            Point p, q;
            if (clip(line[k], line[k + 1], 0, 0, w - 1, h - 1, p, q)) out.push_back({p, q});
        }
    return out;
}

// Connected components of samples over intact edges: a component id per sample.
inline std::vector<int> components(const Cuts& c) {
    const int w = c.w, h = c.h;
    std::vector<int> parent(std::size_t(w) * h);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
        while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
        return a;
    };
    auto unite = [&](int a, int b) { parent[std::size_t(find(a))] = find(b); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x + 1 < w && !c.h_cut(x, y)) unite(y * w + x, y * w + x + 1);
            if (y + 1 < h && !c.v_cut(x, y)) unite(y * w + x, (y + 1) * w + x);
        }
    std::vector<int> id(parent.size());
    for (std::size_t k = 0; k < id.size(); ++k) id[k] = find(int(k));
    return id;
}

inline std::size_t component_count(const std::vector<int>& id) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < id.size(); ++k) n += id[k] == int(k);
    return n;
}

}  // namespace oracle

namespace bixels {
// gtest prints code grids as the oracle does, value by value.
inline void PrintTo(const CodeGrid& g, std::ostream* os) { oracle::PrintTo(oracle::Codes(g), os); }
}  // namespace bixels
