#include "bixels/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "bixels/code.hpp"
#include "bixels/error.hpp"

namespace bixels {

namespace {

// Work bounds: lattice crossings an input may need (beyond this it is refused rather than
// left to run for hours), and segments per tile searched pairwise for junctions.
constexpr double kMaxCrossings = 2e8;
constexpr std::size_t kMaxJunctionSegments = 256;
// How far a point may slide from its target along the pieces, per unit of distance gained.
constexpr double kTargetWeight = 0.25;
// Coordinates beyond this are refused: differences of them stay exact enough to clip.
constexpr double kMaxCoordinate = 1e12;
// Spacing of the points the report's distance is measured on.
constexpr double kDistanceStep = 1.0 / 32.0;

// Markers in PiecePoint::turn for points that are not interior vertices.
constexpr double kCrossingPoint = -1.0;
constexpr double kEndPoint = -2.0;

// Plain square roots: std::hypot's care against overflow costs much and is not needed for
// coordinates bounded by kMaxCoordinate.
double dist(Point a, Point b) { return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)); }

double dist2_to_segment(Point p, Point a, Point b) {
    const double vx = b.x - a.x, vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    double t = len2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double dx = p.x - (a.x + t * vx), dy = p.y - (a.y + t * vy);
    return dx * dx + dy * dy;
}

double dist_to_segment(Point p, Point a, Point b) { return std::sqrt(dist2_to_segment(p, a, b)); }

double orient(Point a, Point b, Point c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Where closed segments ab and cd meet, if they do at one point (collinear overlaps are not
// junctions). A shared end point is returned exactly.
bool intersect(Point a, Point b, Point c, Point d, Point& out) {
    if (a == c || a == d) { out = a; return true; }
    if (b == c || b == d) { out = b; return true; }
    const double d1 = orient(c, d, a), d2 = orient(c, d, b);
    const double d3 = orient(a, b, c), d4 = orient(a, b, d);
    if (d1 == 0 && d2 == 0) return false;
    if ((d1 > 0 && d2 > 0) || (d1 < 0 && d2 < 0) || (d3 > 0 && d4 > 0) || (d3 < 0 && d4 < 0))
        return false;
    const double t = d1 / (d1 - d2);
    out = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    return true;
}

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

Point lerp(Point p, Point q, double t) {
    if (t == 0.0) return p;
    if (t == 1.0) return q;
    return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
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
                        " lies more than 1e12 pixels from the image");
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

// Lattice crossings the walk will take, roughly: refuse what would not finish.
double crossing_estimate(const Prepared& p, int width, int height) {
    double total = 0;
    for (std::size_t s = 0; s + 1 < p.points.size(); ++s) {
        const Point a = p.points[s], b = p.points[s + 1];
        double t0, t1;
        if (clip(a, b, -0.5, -0.5, width - 0.5, height - 0.5, t0, t1))
            total += (t1 - t0) * (std::fabs(b.x - a.x) + std::fabs(b.y - a.y)) + 2;
    }
    return total;
}

struct PiecePoint {
    Point p;
    double turn;  // >= 0 at an interior vertex, else kCrossingPoint or kEndPoint
};

// One visit of a polyline to a tile: its points from entry to exit, clipped to the tile.
constexpr std::uint64_t kNoEdge = ~std::uint64_t(0);

struct Piece {
    long long tile;  // ty * (width - 1) + tx, or -1 once merged away
    std::size_t begin, end;  // range in Walker::points
    std::size_t line;        // which polyline
    std::uint64_t exit_edge = kNoEdge;  // the edge it leaves the tile by
};

// Follows polylines through the cells of the sample lattice, recording each edge crossed
// and each piece inside a tile.
class Walker {
public:
    Walker(int width, int height) : w_(width), h_(height) {}

    std::vector<PiecePoint> points;
    std::vector<Piece> pieces;
    std::vector<std::uint64_t> crossed;  // edge keys, one per crossing
    long long merged = 0;                // crossings a loop's parity took away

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
void join_bulges(std::vector<Piece>& pieces, const std::vector<std::uint8_t>& codes) {
    auto uncut = [&](std::uint64_t e) {
        return e != kNoEdge && (codes[e / 2] & (e % 2 ? Code::kHIntact : Code::kVIntact));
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

// The grid point (i, j) of tile (tx, ty) nearest a point.
void round_to_grid(Point target, int tx, int ty, int& i, int& j) {
    i = Code::point_index(target.x - tx);
    j = Code::point_index(target.y - ty);
}

Point grid_point(int tx, int ty, int i, int j) {
    return {tx + Code::point_offset(i), ty + Code::point_offset(j)};
}

struct Segment {
    Point a, b;
    std::size_t piece;
};

// The boundary point of one tile from the pieces passing through it (rules in the header).
// Returns true when the point is free to move (not a junction, end or corner).
bool choose_point(int tx, int ty, int tiles_x, int tiles_y, const std::vector<std::size_t>& piece_ids,
                  const std::vector<Piece>& pieces, const std::vector<PiecePoint>& pts,
                  const RasterizeOptions& options, int& i, int& j) {
    std::vector<Segment> segs;
    for (std::size_t k : piece_ids)
        for (std::size_t m = pieces[k].begin; m + 1 < pieces[k].end; ++m)
            segs.push_back({pts[m].p, pts[m + 1].p, k});

    auto mean_rounded = [&](const std::vector<Point>& ps) {
        Point c{0, 0};
        for (const Point& p : ps) { c.x += p.x; c.y += p.y; }
        round_to_grid({c.x / ps.size(), c.y / ps.size()}, tx, ty, i, j);
    };

    // 1. Junctions: pieces meeting or crossing.
    if (piece_ids.size() > 1 && segs.size() <= kMaxJunctionSegments) {
        std::vector<Point> meets;
        Point x;
        for (std::size_t a = 0; a < segs.size(); ++a)
            for (std::size_t b = a + 1; b < segs.size(); ++b)
                if (segs[a].piece != segs[b].piece && intersect(segs[a].a, segs[a].b, segs[b].a, segs[b].b, x))
                    meets.push_back(x);
        if (!meets.empty()) {
            mean_rounded(meets);
            return false;
        }
    }
    // 2. Ends of open polylines.
    std::vector<Point> ends;
    for (std::size_t k : piece_ids)
        for (std::size_t m = pieces[k].begin; m < pieces[k].end; ++m)
            if (pts[m].turn == kEndPoint) ends.push_back(pts[m].p);
    if (!ends.empty()) {
        mean_rounded(ends);
        return false;
    }

    // 3. The sharpest corner strictly inside the tile.
    auto inside = [&](Point p) { return p.x > tx && p.x < tx + 1 && p.y > ty && p.y < ty + 1; };
    auto on_grid_edge = [&](Point p) {
        return p.x == 0 || p.y == 0 || p.x == tiles_x || p.y == tiles_y;
    };
    double sharpest = options.corner_angle;
    const Point* corner = nullptr;
    for (std::size_t k : piece_ids)
        for (std::size_t m = pieces[k].begin; m < pieces[k].end; ++m)
            if (pts[m].turn > sharpest && inside(pts[m].p)) {
                sharpest = pts[m].turn;
                corner = &pts[m].p;
            }
    if (corner) {
        round_to_grid(*corner, tx, ty, i, j);
        return false;
    }

    // 4-5. The longest piece's vertex nearest its middle, or the middle itself (pieces that
    // share a tile without meeting are one boundary merged, or one curve bulging over an
    // edge it does not cut); then the grid point near that target closest to the pieces.
    Point target{0, 0};
    double longest = -1;
    for (std::size_t k : piece_ids) {
        const Piece& pc = pieces[k];
        double length = 0;
        for (std::size_t m = pc.begin; m + 1 < pc.end; ++m) length += dist(pts[m].p, pts[m + 1].p);
        Point middle = pts[pc.begin].p;
        double run = 0;
        for (std::size_t m = pc.begin; m + 1 < pc.end; ++m) {
            const double l = dist(pts[m].p, pts[m + 1].p);
            if (run + l >= length / 2 && l > 0) {
                middle = lerp(pts[m].p, pts[m + 1].p, (length / 2 - run) / l);
                break;
            }
            run += l;
        }
        // Where the piece leaves the tile grid, the stored boundary can only leave
        // perpendicular to the edge, so the point stays near the exit, not the middle.
        for (std::size_t m = pc.begin; m < pc.end; ++m)
            if (pts[m].turn == kCrossingPoint && on_grid_edge(pts[m].p)) {
                middle = pts[m].p;
                break;
            }
        Point choice = middle;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t m = pc.begin; m < pc.end; ++m)
            if (pts[m].turn >= 0 && inside(pts[m].p) && dist(pts[m].p, middle) < best) {
                best = dist(pts[m].p, middle);
                choice = pts[m].p;
            }
        if (length > longest) {
            longest = length;
            target = choice;
        }
    }

    int i0, j0;
    round_to_grid(target, tx, ty, i0, j0);
    i = i0;
    j = j0;
    double best = std::numeric_limits<double>::infinity();
    for (int di = -2; di <= 2; ++di)
        for (int dj = -2; dj <= 2; ++dj) {
            const int ci = i0 + di, cj = j0 + dj;
            if (ci < 0 || cj < 0 || ci >= Code::kPointSteps || cj >= Code::kPointSteps) continue;
            const Point g = grid_point(tx, ty, ci, cj);
            double d = std::numeric_limits<double>::infinity();
            for (const Segment& s : segs) d = std::min(d, dist_to_segment(g, s.a, s.b));
            if (segs.empty()) d = 0;
            const double score = d + kTargetWeight * dist(g, target);
            // Ties go to the grid point nearest the target, so exact input comes back.
            if (score < best || (score == best && dist(g, target) < dist(grid_point(tx, ty, i, j), target))) {
                best = score;
                i = ci;
                j = cj;
            }
        }
    return true;
}

// Second pass over the free points: a point chosen on a curve lets the chords to its
// neighbours cut inside the curve; moving it a grid step or two, judged by the largest
// distance between input and stored boundary around the tile, balances the two.
class PointRefiner {
public:
    struct TileWork {
        long long tile;
        std::size_t begin, end;  // its pieces, in `order`
        bool free;
    };

    PointRefiner(int width, int height, std::vector<std::uint8_t>& codes, const std::vector<TileWork>& tiles,
                 const std::vector<std::size_t>& order, const std::vector<Piece>& pieces,
                 const std::vector<PiecePoint>& points)
        : w_(width), h_(height), codes_(codes), tiles_(tiles), order_(order), pieces_(pieces), points_(points) {
        for (std::size_t k = 0; k < tiles_.size(); ++k) index_[tiles_[k].tile] = k;
    }

    void run(int sweeps) {
        for (int sweep = 0; sweep < sweeps; ++sweep)
            for (const TileWork& t : tiles_) {
                if (!t.free || t.end - t.begin > kMaxPieces) continue;  // curves, not tangles
                const int tx = int(t.tile % (w_ - 1)), ty = int(t.tile / (w_ - 1));
                std::uint8_t& code = codes_[std::size_t(ty) * w_ + tx];
                const int i0 = (code >> 3) & 7, j0 = code & 7;
                const double now = cost(t, grid_point(tx, ty, i0, j0));
                if (now <= kGoodEnough) continue;
                double best = now - 1e-9;
                int bi = i0, bj = j0;
                for (int di = -2; di <= 2; ++di)
                    for (int dj = -2; dj <= 2; ++dj) {
                        const int ci = i0 + di, cj = j0 + dj;
                        if ((!di && !dj) || ci < 0 || cj < 0 || ci > 7 || cj > 7) continue;
                        const Point g = grid_point(tx, ty, ci, cj);
                        if (distance_to_input(t.tile, g) > kMaxOffset) continue;  // stays on the curve
                        const double c = cost(t, g);
                        if (c < best) {
                            best = c;
                            bi = ci;
                            bj = cj;
                        }
                    }
                code = static_cast<std::uint8_t>((code & 0xC0) | (bi << 3) | bj);
            }
    }

private:
    static constexpr double kGoodEnough = 0.07;
    static constexpr double kMaxOffset = 0.1;
    static constexpr std::size_t kMaxPieces = 3;
    static constexpr double kStep = 1.0 / 16.0;

    int w_, h_;
    std::vector<std::uint8_t>& codes_;
    const std::vector<TileWork>& tiles_;
    const std::vector<std::size_t>& order_;
    const std::vector<Piece>& pieces_;
    const std::vector<PiecePoint>& points_;
    std::unordered_map<long long, std::size_t> index_;

    bool cut_h(int x, int y) const { return !(codes_[std::size_t(y) * w_ + x] & Code::kHIntact); }
    bool cut_v(int x, int y) const { return !(codes_[std::size_t(y) * w_ + x] & Code::kVIntact); }

    Point point_of(long long tile, long long moved, Point g) const {
        if (tile == moved) return g;
        const int tx = int(tile % (w_ - 1)), ty = int(tile / (w_ - 1));
        const Code c(codes_[std::size_t(ty) * w_ + tx]);
        return {tx + c.xp(), ty + c.yp()};
    }

    // The stored segments of a tile, with tile `moved` holding point g; each with the tile
    // across its side (-1 for exits).
    void stored(long long tile, long long moved, Point g, std::vector<std::pair<Point, Point>>& segs,
                std::vector<long long>* across) const {
        segs.clear();
        if (across) across->clear();
        const int tx = int(tile % (w_ - 1)), ty = int(tile / (w_ - 1));
        const Point p = point_of(tile, moved, g);
        auto add = [&](Point q, long long other) {
            segs.emplace_back(p, q);
            if (across) across->push_back(other);
        };
        const long long tiles_x = w_ - 1;
        if (cut_h(tx, ty)) ty > 0 ? add(point_of(tile - tiles_x, moved, g), tile - tiles_x) : add({p.x, 0.0}, -1);
        if (cut_v(tx + 1, ty))
            tx + 1 < w_ - 1 ? add(point_of(tile + 1, moved, g), tile + 1) : add({double(tx + 1), p.y}, -1);
        if (cut_h(tx, ty + 1))
            ty + 1 < h_ - 1 ? add(point_of(tile + tiles_x, moved, g), tile + tiles_x) : add({p.x, double(ty + 1)}, -1);
        if (cut_v(tx, ty)) tx > 0 ? add(point_of(tile - 1, moved, g), tile - 1) : add({0.0, p.y}, -1);
    }

    template <class F>
    void each_input_segment(long long tile, F&& f) const {
        auto it = index_.find(tile);
        if (it == index_.end()) return;
        const TileWork& t = tiles_[it->second];
        for (std::size_t k = t.begin; k < t.end; ++k) {
            const Piece& pc = pieces_[order_[k]];
            for (std::size_t m = pc.begin; m + 1 < pc.end; ++m) f(points_[m].p, points_[m + 1].p);
        }
    }

    template <class F>
    static void along(Point a, Point b, F&& f) {
        const int n = std::max(1, static_cast<int>(std::ceil(dist(a, b) / kStep)));
        for (int k = 0; k <= n; ++k) f(lerp(a, b, double(k) / n));
    }

    double distance_to_input(long long tile, Point p) const {
        double d2 = std::numeric_limits<double>::infinity();
        each_input_segment(tile, [&](Point a, Point b) { d2 = std::min(d2, dist2_to_segment(p, a, b)); });
        return std::sqrt(d2);
    }

    // Input pieces of a tile against its stored segments: the largest distance.
    double input_to_stored(long long tile, const std::vector<std::pair<Point, Point>>& segs) const {
        double worst = 0;
        each_input_segment(tile, [&](Point a, Point b) {
            along(a, b, [&](Point p) {
                double d2 = std::numeric_limits<double>::infinity();
                for (const auto& s : segs) d2 = std::min(d2, dist2_to_segment(p, s.first, s.second));
                worst = std::max(worst, d2);
            });
        });
        return std::sqrt(worst);
    }

    double cost(const TileWork& t, Point g) const {
        std::vector<std::pair<Point, Point>> segs, other;
        std::vector<long long> across;
        stored(t.tile, t.tile, g, segs, &across);
        double worst = input_to_stored(t.tile, segs);
        for (std::size_t k = 0; k < segs.size(); ++k) {
            // The stored segment against the input on both its tiles.
            double worst2 = 0;
            along(segs[k].first, segs[k].second, [&](Point p) {
                double d2 = std::numeric_limits<double>::infinity();
                auto near = [&](Point a, Point b) { d2 = std::min(d2, dist2_to_segment(p, a, b)); };
                each_input_segment(t.tile, near);
                if (across[k] >= 0) each_input_segment(across[k], near);
                worst2 = std::max(worst2, d2);
            });
            worst = std::max(worst, std::sqrt(worst2));
            if (across[k] >= 0) {
                stored(across[k], t.tile, g, other, nullptr);
                worst = std::max(worst, input_to_stored(across[k], other));
            }
        }
        return worst;
    }
};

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

    // Distance from p to the nearest segment, searching rings of tiles outwards.
    double nearest(Point p) const {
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
                        best2 = std::min(best2, dist2_to_segment(p, s.first, s.second));
                    }
                }
            // Segments not yet seen lie in tiles at least r away.
            if (best2 <= double(r) * r) break;
        }
        return std::sqrt(best2);
    }

    // Largest distance from points along this index's segments to the other index.
    double farthest_from(const SegmentIndex& other) const {
        double worst = 0;
        for (const auto& s : segs_) {
            const int n = std::max(1, static_cast<int>(std::ceil(dist(s.first, s.second) / kDistanceStep)));
            for (int k = 0; k <= n; ++k) worst = std::max(worst, other.nearest(lerp(s.first, s.second, double(k) / n)));
        }
        return worst;
    }

private:
    int tx_, ty_;
    std::vector<std::pair<Point, Point>> segs_;
    std::vector<std::size_t> start_, items_;
};

// The report's tile counts, and its distance between the stored segments and the input.
void measure(const std::vector<std::uint8_t>& codes, int width, int height, const std::vector<Piece>& pieces,
             const std::vector<PiecePoint>& points, const std::vector<std::size_t>& order, RasterReport& report) {
    const int tiles_x = width - 1, tiles_y = height - 1;
    auto at = [&](int x, int y) { return codes[std::size_t(y) * width + x]; };
    auto h_cut = [&](int x, int y) { return !(at(x, y) & Code::kHIntact); };
    auto v_cut = [&](int x, int y) { return !(at(x, y) & Code::kVIntact); };
    std::vector<std::pair<Point, Point>> stored;
    std::vector<long long> stored_a, stored_b;
    auto bp = [&](int tx, int ty) {
        const Code c(at(tx, ty));
        return Point{tx + c.xp(), ty + c.yp()};
    };
    auto add_stored = [&](Point a, long long ta, Point b, long long tb) {
        stored.emplace_back(a, b);
        stored_a.push_back(ta);
        stored_b.push_back(tb);
    };
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            const bool ab = h_cut(tx, ty), bc = v_cut(tx + 1, ty), cd = h_cut(tx, ty + 1), da = v_cut(tx, ty);
            const int n = ab + bc + cd + da;
            if (!n) continue;
            ++report.tiles_used;
            if (n >= 3) ++report.junctions;
            const Point p = bp(tx, ty);
            const long long t = static_cast<long long>(ty) * tiles_x + tx;
            // Segments to the right and below, and the exits at the grid edge.
            if (bc) {
                if (tx + 1 < tiles_x) add_stored(p, t, bp(tx + 1, ty), t + 1);
                else add_stored(p, t, {double(tx + 1), p.y}, t);
            }
            if (cd) {
                if (ty + 1 < tiles_y) add_stored(p, t, bp(tx, ty + 1), t + tiles_x);
                else add_stored(p, t, {p.x, double(ty + 1)}, t);
            }
            if (ab && ty == 0) add_stored(p, t, {p.x, 0.0}, t);
            if (da && tx == 0) add_stored(p, t, {0.0, p.y}, t);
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
        report.max_distance = std::max(input_index.farthest_from(stored_index), stored_index.farthest_from(input_index));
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

    Rasterized out;
    out.width = width;
    out.height = height;
    RasterReport& report = out.report;

    std::vector<Prepared> lines;
    double estimate = 0;
    for (std::size_t k = 0; k < boundaries.size(); ++k) {
        Prepared p = prepare(boundaries[k], k);
        if (p.points.size() < 2) {
            ++report.uncut_polylines;
            continue;
        }
        estimate += crossing_estimate(p, width, height);
        lines.push_back(std::move(p));
    }
    if (estimate > kMaxCrossings)
        throw Error("boundaries are too complex to rasterise into " + std::to_string(width) + " x " +
                    std::to_string(height) + " samples: about " + std::to_string(static_cast<long long>(estimate)) +
                    " lattice crossings (limit " + std::to_string(static_cast<long long>(kMaxCrossings)) + ")");

    Walker walker(width, height);
    for (const Prepared& line : lines) {
        if (!walker.walk(line, std::size_t(&line - lines.data()))) ++(line.closed ? report.dropped_loops : report.uncut_polylines);
    }
    report.merged_pieces = walker.merged;

    // Cuts: every edge crossed, once; further crossings of it merge into its segment.
    std::vector<std::uint8_t>& codes = out.codes;
    codes.assign(std::size_t(width) * std::size_t(height), Code::kNoBoundary);
    std::sort(walker.crossed.begin(), walker.crossed.end());
    for (std::size_t k = 0; k < walker.crossed.size(); ++k) {
        const std::uint64_t key = walker.crossed[k];
        if (k > 0 && walker.crossed[k - 1] == key) {
            ++report.merged_pieces;
            continue;
        }
        ++report.cut_edges;
        codes[key / 2] &= static_cast<std::uint8_t>(key % 2 ? ~Code::kHIntact : ~Code::kVIntact);
    }
    auto at = [&](int x, int y) -> std::uint8_t& { return codes[std::size_t(y) * width + x]; };
    auto h_cut = [&](int x, int y) { return !(at(x, y) & Code::kHIntact); };
    auto v_cut = [&](int x, int y) { return !(at(x, y) & Code::kVIntact); };

    join_bulges(walker.pieces, codes);

    // Points: one per tile, from the pieces visiting it.
    const int tiles_x = width - 1, tiles_y = height - 1;
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < walker.pieces.size(); ++k)
        if (walker.pieces[k].tile >= 0) order.push_back(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return walker.pieces[a].tile < walker.pieces[b].tile; });
    std::vector<std::size_t> group;
    std::vector<PointRefiner::TileWork> tiles;
    for (std::size_t k = 0; k < order.size();) {
        const long long tile = walker.pieces[order[k]].tile;
        const std::size_t begin = k;
        group.clear();
        while (k < order.size() && walker.pieces[order[k]].tile == tile) group.push_back(order[k++]);
        const int tx = int(tile % tiles_x), ty = int(tile / tiles_x);
        if (!(h_cut(tx, ty) || v_cut(tx + 1, ty) || h_cut(tx, ty + 1) || v_cut(tx, ty))) continue;
        int i, j;
        const bool free = choose_point(tx, ty, tiles_x, tiles_y, group, walker.pieces, walker.points, options, i, j);
        at(tx, ty) = static_cast<std::uint8_t>((at(tx, ty) & 0xC0) | (i << 3) | j);
        tiles.push_back({tile, begin, k, free});
    }
    PointRefiner(width, height, codes, tiles, order, walker.pieces, walker.points).run(2);

    measure(codes, width, height, walker.pieces, walker.points, order, report);
    return out;
}

}  // namespace bixels
