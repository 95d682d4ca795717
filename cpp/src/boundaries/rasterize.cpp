#include "bixels/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <unordered_map>

#include "bixels/boundary_graph.hpp"
#include "bixels/boundary_stats.hpp"
#include "bixels/code.hpp"
#include "bixels/error.hpp"
#include "bixels/parallel.hpp"
#include "bixels/tile.hpp"
#include "boundaries/point_placement.hpp"

namespace bixels {

using namespace raster;

namespace {

// Memory rasterising takes per tile side crossed, about (its records along the walk, for
// placing points and for measuring the report's distance; measured: 250-350 bytes), for
// the message refusing more than RasterizeOptions::max_crossings.
constexpr long long kBytesPerCrossing = 300;
// Spacing of the points the report's distance is measured on, and the work it may take
// (point-to-segment distances) before the spacing grows.
constexpr double kDistanceStep = 1.0 / 32.0;
constexpr double kMaxDistanceWork = 1e8;

// The cell (unit square [k, k+1)) holding coordinate v, clamped to [-1, hi]: everything
// below the sample range is cell -1, everything from the last sample row or column on is hi.
int cell_of(double v, int hi) {
    if (!(v >= 0.0)) return -1;
    if (v >= hi) return hi;
    return static_cast<int>(std::floor(v));
}

// Liang-Barsky: the parameter range of p + t (q - p), t in [0, 1], inside the rectangle.
bool clip(Point p, Point q, double x0, double y0, double x1, double y1, double& t0, double& t1) {
    t0 = 0.0;
    t1 = 1.0;
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double pk[4] = {-dx, dx, -dy, dy};
    const double qk[4] = {p.x - x0, x1 - p.x, p.y - y0, y1 - p.y};
    for (int k = 0; k < 4; ++k) {
        if (pk[k] == 0) {
            if (qk[k] < 0) return false;
            continue;
        }
        const double r = qk[k] / pk[k];
        if (pk[k] < 0) t0 = std::max(t0, r);
        else t1 = std::min(t1, r);
    }
    return t0 <= t1;
}

// A polyline ready to walk: consecutive duplicates removed, the turn at each vertex known.
struct Prepared {
    Polyline points;
    std::vector<double> turn;  // turning angle at each vertex (radians); ends of open ones kEndPoint
    bool closed = false;
};

double turn_angle(Point a, Point b, Point c) {
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    return std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy);
}

Prepared prepare(const Polyline& in, std::size_t index) {
    Prepared out;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Point p = in[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
            throw Error("boundary polyline " + std::to_string(index) + ": point " + std::to_string(i) +
                        " has a coordinate that is not a finite number");
        if (std::fabs(p.x) > kMaxCoordinate || std::fabs(p.y) > kMaxCoordinate)
            throw Error("boundary polyline " + std::to_string(index) + ": point " + std::to_string(i) +
                        " lies more than " + max_coordinate_text() + " pixels from the image");
        if (out.points.empty() || out.points.back() != p) out.points.push_back(p);
    }
    const std::size_t n = out.points.size();
    out.closed = is_closed(out.points);
    out.turn.assign(n, kEndPoint);
    for (std::size_t i = 1; i + 1 < n; ++i)
        out.turn[i] = turn_angle(out.points[i - 1], out.points[i], out.points[i + 1]);
    if (out.closed) out.turn[0] = out.turn[n - 1] = turn_angle(out.points[n - 2], out.points[0], out.points[1]);
    return out;
}

// Boundaries given more than once (an SVG shape drawn again, or by <use>; a loop from
// another vertex or the other way round) are one boundary. The copies would meet each
// other in every tile they cross, as false junctions pulling every point off the curve,
// and pile up work, so each copy after the first is dropped before anything is counted.
class RepeatFilter {
public:
    // Whether this polyline was seen before (remembering it if not).
    bool repeated(const Prepared& p) {
        Polyline key = canonical(p);
        std::uint64_t h = 1469598103934665603ull;
        for (const Point& q : key)
            for (double v : {q.x + 0.0, q.y + 0.0}) {  // + 0.0: -0 and 0 are one coordinate
                std::uint64_t bits;
                std::memcpy(&bits, &v, sizeof bits);
                h = (h ^ bits) * 1099511628211ull;
            }
        std::vector<Polyline>& same_hash = seen_[h];
        if (std::find(same_hash.begin(), same_hash.end(), key) != same_hash.end()) return true;
        same_hash.push_back(std::move(key));
        return false;
    }

private:
    // One form for every way of writing the same boundary: an open polyline read from its
    // smaller end, a loop from its smallest vertex in the direction of the smaller neighbour.
    static Polyline canonical(const Prepared& p) {
        auto less = [](Point a, Point b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
        Polyline out = p.points;
        if (!p.closed) {
            Polyline back(out.rbegin(), out.rend());
            if (std::lexicographical_compare(back.begin(), back.end(), out.begin(), out.end(), less)) out.swap(back);
            return out;
        }
        out.pop_back();  // the loop's closing repeat of its first vertex
        const std::size_t n = out.size();
        const Point smallest = *std::min_element(out.begin(), out.end(), less);
        Polyline best;
        for (std::size_t s = 0; s < n; ++s) {
            if (out[s] != smallest) continue;
            for (bool forward : {true, false}) {
                Polyline c(n);
                for (std::size_t k = 0; k < n; ++k) c[k] = out[forward ? (s + k) % n : (s + n - k) % n];
                if (best.empty() || std::lexicographical_compare(c.begin(), c.end(), best.begin(), best.end(), less))
                    best.swap(c);
            }
        }
        best.push_back(best.front());
        return best;
    }
    std::unordered_map<std::uint64_t, std::vector<Polyline>> seen_;
};

// The tile sides the walk will cross (the steps it takes from cell to cell), counted from
// each segment's end cells once clipped to the image: what its records cost.
double crossing_count(const Prepared& p, int width, int height) {
    double total = 0;
    for (std::size_t s = 0; s + 1 < p.points.size(); ++s) {
        const Point a = p.points[s], b = p.points[s + 1];
        double t0, t1;
        if (!clip(a, b, -0.5, -0.5, width - 0.5, height - 0.5, t0, t1)) continue;
        const Point a0 = lerp(a, b, t0), b0 = lerp(a, b, t1);
        total += std::abs(cell_of(b0.x, width - 1) - cell_of(a0.x, width - 1)) +
                 std::abs(cell_of(b0.y, height - 1) - cell_of(a0.y, height - 1));
    }
    return total;
}

// Follows polylines through the cells of the sample lattice, recording each edge crossed
// and each piece inside a tile.
class Walker {
public:
    Walker(int width, int height) : w_(width), h_(height) {}

    std::vector<PiecePoint> points;
    std::vector<Piece> pieces;
    std::vector<std::uint64_t> crossed;  // edge keys, one per crossing
    long long merged = 0;                // crossings a loop's parity took away

    // Room for the records of walking polylines of `vertices` points over `crossings` tile sides.
    void reserve(std::size_t crossings, std::size_t vertices, std::size_t polylines) {
        crossed.reserve(crossings);
        pieces.reserve(crossings + polylines);
        points.reserve(2 * crossings + vertices);
    }

    static std::uint64_t v_edge(int x, int y, int w) { return (std::uint64_t(y) * w + x) * 2; }
    static std::uint64_t h_edge(int x, int y, int w) { return (std::uint64_t(y) * w + x) * 2 + 1; }

    // Walks one polyline; keeps its pieces and returns true when it cuts a sample edge.
    bool walk(const Prepared& line, std::size_t id) {
        line_ = id;
        const std::size_t points_before = points.size(), pieces_before = pieces.size(),
                          crossed_before = crossed.size();
        const Polyline& v = line.points;
        const std::size_t n = v.size();
        cx_ = cell_of(v[0].x, w_ - 1);
        cy_ = cell_of(v[0].y, h_ - 1);
        open_piece();
        add(v[0], line.turn[0]);
        for (std::size_t s = 0; s + 1 < n; ++s) walk_segment(line, s);
        close_piece();

        // A loop separates an edge's samples only where it crosses the edge an odd number
        // of times; the other crossings (a bulge over the edge) merge away.
        if (line.closed) {
            std::sort(crossed.begin() + std::ptrdiff_t(crossed_before), crossed.end());
            std::size_t keep = crossed_before;
            for (std::size_t k = crossed_before; k < crossed.size();) {
                std::size_t e = k;
                while (e < crossed.size() && crossed[e] == crossed[k]) ++e;
                if ((e - k) % 2) crossed[keep++] = crossed[k];
                merged += (e - k) - (e - k) % 2;
                k = e;
            }
            crossed.resize(keep);
        }
        if (crossed.size() == crossed_before) {
            points.resize(points_before);
            pieces.resize(pieces_before);
            return false;
        }
        // A closed loop's first and last pieces are one visit, split at the seam.
        if (line.closed && pieces.size() - pieces_before >= 2) {
            Piece& first = pieces[pieces_before];
            Piece& last = pieces.back();
            if (first.tile >= 0 && first.tile == last.tile && last.end == points.size()) {
                for (std::size_t k = first.begin; k < first.end; ++k) points.push_back(points[k]);
                last.end = points.size();
                first.tile = -1;
            }
        }
        return true;
    }

private:
    int w_, h_;
    int cx_ = -1, cy_ = -1;
    std::size_t line_ = 0;
    long long current_ = -1;  // the open piece, or -1 outside the tile grid

    bool in_tile() const { return cx_ >= 0 && cy_ >= 0 && cx_ < w_ - 1 && cy_ < h_ - 1; }

    void open_piece() {
        if (!in_tile()) {
            current_ = -1;
            return;
        }
        current_ = static_cast<long long>(pieces.size());
        pieces.push_back({static_cast<long long>(cy_) * (w_ - 1) + cx_, points.size(), points.size(), line_});
    }
    void close_piece() {
        if (current_ >= 0) pieces[std::size_t(current_)].end = points.size();
        current_ = -1;
    }
    void add(Point p, double turn) {
        if (current_ >= 0) points.push_back({p, turn});
    }

    void walk_segment(const Prepared& line, std::size_t s) {
        const Point p = line.points[s], q = line.points[s + 1];
        const bool last = s + 2 == line.points.size();
        double t0, t1;
        if (!clip(p, q, -0.5, -0.5, w_ - 0.5, h_ - 0.5, t0, t1)) {
            // Wholly outside the image: no edge to cross, no tile to visit.
            close_piece();
            cx_ = cell_of(q.x, w_ - 1);
            cy_ = cell_of(q.y, h_ - 1);
            return;
        }
        const Point p0 = lerp(p, q, t0), p1 = lerp(p, q, t1);
        if (t0 > 0) {  // enters the image from outside: starts in an outer cell
            close_piece();
            cx_ = cell_of(p0.x, w_ - 1);
            cy_ = cell_of(p0.y, h_ - 1);
        }
        // The lines crossed on each axis, in order; t grows along each list, and the walk
        // takes the nearer next crossing, x first on ties.
        const int ax = cx_, bx = cell_of(p1.x, w_ - 1);
        const int ay = cy_, by = cell_of(p1.y, h_ - 1);
        const int sx = bx > ax ? 1 : -1, sy = by > ay ? 1 : -1;
        int nx = std::abs(bx - ax), ny = std::abs(by - ay);
        int kx = sx > 0 ? ax + 1 : ax, ky = sy > 0 ? ay + 1 : ay;  // next line on each axis
        while (nx > 0 || ny > 0) {
            const double tx = nx > 0 ? (kx - p.x) / (q.x - p.x) : 2.0;
            const double ty = ny > 0 ? (ky - p.y) / (q.y - p.y) : 2.0;
            if (tx <= ty) {
                double y = p.y + tx * (q.y - p.y);
                std::uint64_t edge = kNoEdge;
                if (cy_ >= 0 && cy_ < h_ - 1) {
                    y = std::clamp(y, double(cy_), double(cy_ + 1));
                    crossed.push_back(edge = v_edge(kx, cy_, w_));
                }
                step({double(kx), y}, sx, 0, edge);
                kx += sx;
                --nx;
            } else {
                double x = p.x + ty * (q.x - p.x);
                std::uint64_t edge = kNoEdge;
                if (cx_ >= 0 && cx_ < w_ - 1) {
                    x = std::clamp(x, double(cx_), double(cx_ + 1));
                    crossed.push_back(edge = h_edge(cx_, ky, w_));
                }
                step({x, double(ky)}, 0, sy, edge);
                ky += sy;
                --ny;
            }
        }
        if (t1 < 1.0) {
            close_piece();  // leaves the image; the vertex q is outside
            return;
        }
        if (!last) add(q, line.turn[s + 1]);
        else if (!line.closed) add(q, kEndPoint);
    }

    void step(Point at, int dx, int dy, std::uint64_t edge) {
        add(at, kCrossingPoint);
        if (current_ >= 0) pieces[std::size_t(current_)].exit_edge = edge;
        close_piece();
        cx_ += dx;
        cy_ += dy;
        open_piece();
        add(at, kCrossingPoint);
    }
};

// A curve that bulges over an edge without cutting it (or out of the image and back)
// visits its tile once, not twice: join the visits, bulge included.
void join_bulges(std::vector<Piece>& pieces, const CodeGrid& codes) {
    auto uncut = [&](std::uint64_t e) {
        if (e == kNoEdge) return false;
        const int x = int(e / 2 % std::uint64_t(codes.width())), y = int(e / 2 / std::uint64_t(codes.width()));
        const Code c = codes.code(x, y);
        return e % 2 ? c.h_intact() : c.v_intact();
    };
    auto follows = [&](std::size_t a, std::size_t b) {
        return b < pieces.size() && pieces[a].end == pieces[b].begin && pieces[a].line == pieces[b].line;
    };
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        if (pieces[k].tile < 0) continue;
        std::size_t last = k;
        while (uncut(pieces[k].exit_edge)) {
            std::size_t next = last + 1;
            if (!follows(k, next)) break;
            if (pieces[next].tile != pieces[k].tile) {  // through a bulge, whose piece stays for its tile
                if (!uncut(pieces[next].exit_edge) || !follows(next, next + 1) ||
                    pieces[next + 1].tile != pieces[k].tile)
                    break;
                ++next;
            }
            pieces[k].end = pieces[next].end;
            pieces[k].exit_edge = pieces[next].exit_edge;
            pieces[next].tile = -1;
            last = next;
        }
    }
}

// Segments bucketed by tile, for nearest-segment queries.
class SegmentIndex {
public:
    SegmentIndex(int tiles_x, int tiles_y, std::vector<std::pair<Point, Point>> segs,
                 const std::vector<long long>& tile_of_a, const std::vector<long long>& tile_of_b)
        : tx_(tiles_x), ty_(tiles_y), segs_(std::move(segs)) {
        const std::size_t cells = std::size_t(tx_) * std::size_t(ty_);
        start_.assign(cells + 1, 0);
        auto each = [&](auto&& f) {
            for (std::size_t s = 0; s < segs_.size(); ++s) {
                f(tile_of_a[s], s);
                if (tile_of_b[s] != tile_of_a[s] && tile_of_b[s] >= 0) f(tile_of_b[s], s);
            }
        };
        each([&](long long t, std::size_t) { ++start_[std::size_t(t) + 1]; });
        for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        items_.resize(start_[cells]);
        std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
        each([&](long long t, std::size_t s) { items_[fill[std::size_t(t)]++] = s; });
    }

    bool empty() const { return segs_.empty(); }

    // Segments per tile that holds any.
    double load() const {
        std::size_t used = 0;
        for (std::size_t c = 0; c + 1 < start_.size(); ++c) used += start_[c + 1] > start_[c];
        return used ? double(items_.size()) / double(used) : 0.0;
    }

    // Squared distance from p to the nearest segment, searching rings of tiles outwards;
    // stops as soon as it is known to be at most floor2 (returning a value at most floor2).
    // hint: a segment to try first (the one nearest the previous point, usually near this
    // one too), updated to the nearest found.
    double nearest2(Point p, double floor2, std::size_t& hint) const {
        if (hint < segs_.size()) {
            const double d2 = dist2_to_segment(p, segs_[hint].first, segs_[hint].second);
            if (d2 <= floor2) return d2;
        }
        const int cx = std::clamp(static_cast<int>(std::floor(p.x)), 0, tx_ - 1);
        const int cy = std::clamp(static_cast<int>(std::floor(p.y)), 0, ty_ - 1);
        double best2 = std::numeric_limits<double>::infinity();
        const int max_ring = std::max(tx_, ty_);
        for (int r = 0; r <= max_ring; ++r) {
            for (int y = cy - r; y <= cy + r; ++y)
                for (int x = cx - r; x <= cx + r; ++x) {
                    if (std::max(std::abs(x - cx), std::abs(y - cy)) != r) continue;
                    if (x < 0 || y < 0 || x >= tx_ || y >= ty_) continue;
                    const std::size_t c = std::size_t(y) * tx_ + x;
                    for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
                        const auto& s = segs_[items_[k]];
                        const double d2 = dist2_to_segment(p, s.first, s.second);
                        if (d2 < best2) {
                            best2 = d2;
                            hint = items_[k];
                        }
                    }
                    if (best2 <= floor2) return best2;
                }
            // Segments not yet seen lie in tiles at least r away.
            if (best2 <= double(r) * r) break;
        }
        return best2;
    }

    // Largest distance from points along this index's segments to the other index.
    // Points at most kDistanceStep apart, or fewer on enormous or tangled inputs, so that
    // the work (points, each against the other's segments in the 3 x 3 tiles around it)
    // stays within kMaxDistanceWork. Split over threads: a largest value is the same
    // whatever the order, and a point nearer than the largest so far needs no exact distance.
    double farthest_from(const SegmentIndex& other, int threads) const {
        double length = 0;
        for (const auto& s : segs_) length += dist(s.first, s.second);
        const double per_point = 9.0 * other.load() + 1.0;
        const double step = std::max(kDistanceStep, length * per_point / kMaxDistanceWork);
        double worst2 = 0;
        std::mutex worst_lock;
        parallel_for(0, segs_.size(), threads, 4096, [&](std::size_t first, std::size_t last) {
            double local2 = 0;
            std::size_t hint = other.segs_.size();
            for (std::size_t i = first; i < last; ++i) {
                const auto& s = segs_[i];
                const int n = std::max(1, static_cast<int>(std::ceil(dist(s.first, s.second) / step)));
                // A segment's end is the next one's start, mostly: measured there, once.
                const bool shared_end = i + 1 < segs_.size() && segs_[i + 1].first == s.second;
                for (int k = 0; k <= n - shared_end; ++k)
                    local2 = std::max(local2, other.nearest2(lerp(s.first, s.second, double(k) / n), local2, hint));
            }
            std::lock_guard<std::mutex> hold(worst_lock);
            worst2 = std::max(worst2, local2);
        });
        return std::sqrt(worst2);
    }

private:
    int tx_, ty_;
    std::vector<std::pair<Point, Point>> segs_;
    std::vector<std::size_t> start_, items_;
};

// The report's counts of the codes (those BoundaryStats gives), and its distance between
// the stored segments and the input.
void measure(const CodeGrid& grid, const std::vector<Piece>& pieces, const std::vector<PiecePoint>& points,
             const std::vector<std::size_t>& order, int threads, RasterReport& report) {
    const int tiles_x = grid.width() - 1, tiles_y = grid.height() - 1;
    const PointGraph graph = boundary_graph(grid);
    const BoundaryStats stats = boundary_stats(graph, grid);
    report.tiles_used = stats.points;
    report.junctions = stats.junctions;
    report.cut_edges = stats.segments;

    // The stored segments inside the tile grid (exits end at its edge), each indexed by the
    // tiles of its two ends.
    std::vector<std::pair<Point, Point>> stored;
    std::vector<long long> stored_a, stored_b;
    auto inside = [&](Point p) {
        return Point{std::min(std::max(p.x, 0.0), double(tiles_x)), std::min(std::max(p.y, 0.0), double(tiles_y))};
    };
    auto tile_of = [&](Point p) {
        const int tx = std::min(int(p.x), tiles_x - 1), ty = std::min(int(p.y), tiles_y - 1);
        return static_cast<long long>(ty) * tiles_x + tx;
    };
    for (const auto& [a, b] : graph.edges) {
        const Point pa = inside(graph.nodes[std::size_t(a)]), pb = inside(graph.nodes[std::size_t(b)]);
        const long long ta = tile_of(pa);
        stored.emplace_back(pa, pb);
        stored_a.push_back(ta);
        // An exit's end lies on the grid's edge, in no tile of its own: index it by its point's.
        stored_b.push_back(pb.x == 0 || pb.y == 0 || pb.x == tiles_x || pb.y == tiles_y ? ta : tile_of(pb));
    }

    std::vector<std::pair<Point, Point>> input;
    std::vector<long long> input_tile;
    for (std::size_t k : order) {
        const Piece& pc = pieces[k];
        for (std::size_t m = pc.begin; m + 1 < pc.end; ++m) {
            input.emplace_back(points[m].p, points[m + 1].p);
            input_tile.push_back(pc.tile);
        }
    }
    const SegmentIndex stored_index(tiles_x, tiles_y, std::move(stored), stored_a, stored_b);
    const SegmentIndex input_index(tiles_x, tiles_y, std::move(input), input_tile, input_tile);
    if (!stored_index.empty() && !input_index.empty())
        report.max_distance =
            std::max(input_index.farthest_from(stored_index, threads), stored_index.farthest_from(input_index, threads));
}

}  // namespace

Rasterized rasterize(const std::vector<Polyline>& boundaries, int width, int height,
                     const RasterizeOptions& options) {
    if (width < 2 || height < 2)
        throw Error("rasterising boundaries needs an image of at least 2 x 2 samples, got " +
                    std::to_string(width) + " x " + std::to_string(height));
    if (double(width) * double(height) > 4e9)
        throw Error("image " + std::to_string(width) + " x " + std::to_string(height) +
                    " is too large to rasterise boundaries into");
    if (options.threads < 0)
        throw Error("threads must be 0 (all cores) or positive, got " + std::to_string(options.threads));
    CodeGrid::check_point_bits(options.point_bits, "point_bits");
    if (options.max_crossings < 0)
        throw Error("max_crossings must be 0 or positive, got " + std::to_string(options.max_crossings));

    Rasterized out;
    out.width = width;
    out.height = height;
    RasterReport& report = out.report;

    // The work is counted before it is done: every tile side crossed is a few records
    // (RasterizeOptions::max_crossings), whatever the polylines' points cost.
    std::vector<Prepared> lines;
    double crossings = 0;
    std::size_t vertices = 0;
    RepeatFilter repeats;
    for (std::size_t k = 0; k < boundaries.size(); ++k) {
        Prepared p = prepare(boundaries[k], k);
        if (p.points.size() < 2) {
            ++report.uncut_polylines;
            continue;
        }
        if (repeats.repeated(p)) {
            ++report.repeated_polylines;
            continue;
        }
        crossings += crossing_count(p, width, height);
        if (crossings > double(options.max_crossings))
            throw Error("boundaries cross more than the limit of " + std::to_string(options.max_crossings) +
                        " tile sides (max_crossings) in a " + std::to_string(width) + " x " + std::to_string(height) +
                        " image, reached at polyline " + std::to_string(k) + "; each takes about " +
                        std::to_string(kBytesPerCrossing) + " bytes to rasterise: raise "
                        "RasterizeOptions::max_crossings (max_crossings= in Python) to rasterise them");
        vertices += p.points.size();
        lines.push_back(std::move(p));
    }

    Walker walker(width, height);
    walker.reserve(std::size_t(crossings), vertices, lines.size());
    for (const Prepared& line : lines) {
        if (!walker.walk(line, std::size_t(&line - lines.data()))) ++(line.closed ? report.dropped_loops : report.uncut_polylines);
    }
    report.merged_pieces = walker.merged;

    // Cuts: every edge crossed, once; further crossings of it merge into its segment.
    out.codes = CodeGrid(width, height, options.point_bits);
    CodeGrid& codes = out.codes;
    std::sort(walker.crossed.begin(), walker.crossed.end());
    for (std::size_t k = 0; k < walker.crossed.size(); ++k) {
        const std::uint64_t key = walker.crossed[k];
        if (k > 0 && walker.crossed[k - 1] == key) {
            ++report.merged_pieces;
            continue;
        }
        const int x = int(key / 2 % std::uint64_t(width)), y = int(key / 2 / std::uint64_t(width));
        const Code c = codes.code(x, y);
        codes.set_code(x, y, key % 2 ? c.with_sides(c.v_intact(), false) : c.with_sides(false, c.h_intact()));
    }

    join_bulges(walker.pieces, codes);

    // Points: one per tile, from the pieces visiting it.
    const int tiles_x = width - 1, tiles_y = height - 1;
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < walker.pieces.size(); ++k)
        if (walker.pieces[k].tile >= 0) order.push_back(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return walker.pieces[a].tile < walker.pieces[b].tile; });
    std::vector<std::size_t> group;
    std::vector<TilePieces> tiles;
    for (std::size_t k = 0; k < order.size();) {
        const long long tile = walker.pieces[order[k]].tile;
        const std::size_t begin = k;
        group.clear();
        while (k < order.size() && walker.pieces[order[k]].tile == tile) group.push_back(order[k++]);
        const int tx = int(tile % tiles_x), ty = int(tile / tiles_x);
        if (!tile_has_cut(codes, tx, ty)) continue;
        int i, j;
        const bool free = choose_point(tx, ty, tiles_x, tiles_y, group, walker.pieces, walker.points, options, i, j);
        codes.set_code(tx, ty, codes.code(tx, ty).with_point(i, j));
        tiles.push_back({tile, begin, k, free});
    }
    refine_points(codes, tiles, order, walker.pieces, walker.points, 2, options.threads);

    measure(codes, walker.pieces, walker.points, order, options.threads, report);
    return out;
}

}  // namespace bixels
