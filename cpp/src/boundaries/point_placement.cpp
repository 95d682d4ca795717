#include "boundaries/point_placement.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "bixels/code.hpp"
#include "bixels/parallel.hpp"
#include "bixels/tile.hpp"

namespace bixels::raster {

namespace {

// Segments per tile searched pairwise for junctions (beyond, a tangle: no junction search).
constexpr std::size_t kMaxJunctionSegments = 256;
// How far a point may slide from its target along the pieces, per unit of distance gained.
constexpr double kTargetWeight = 0.25;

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

// The grid point (i, j) of tile (tx, ty) nearest a point, on the grid of p point bits.
void round_to_grid(Point target, int tx, int ty, int p, int& i, int& j) {
    i = Code::point_index(target.x - tx, p);
    j = Code::point_index(target.y - ty, p);
}

Point grid_point(int tx, int ty, int i, int j, int p) {
    return {tx + Code::point_offset(i, p), ty + Code::point_offset(j, p)};
}

struct Segment {
    Point a, b;
    std::size_t piece;
};

}  // namespace

bool choose_point(int tx, int ty, int tiles_x, int tiles_y, const std::vector<std::size_t>& piece_ids,
                  const std::vector<Piece>& pieces, const std::vector<PiecePoint>& pts,
                  const RasterizeOptions& options, int& i, int& j) {
    const int bits = options.point_bits;
    // A side two shapes share is given by both (either way round): it is one segment.
    std::vector<Segment> segs;
    auto same = [](const Segment& s, Point a, Point b) { return (s.a == a && s.b == b) || (s.a == b && s.b == a); };
    for (std::size_t k : piece_ids)
        for (std::size_t m = pieces[k].begin; m + 1 < pieces[k].end; ++m) {
            const Point a = pts[m].p, b = pts[m + 1].p;
            if (segs.size() > kMaxJunctionSegments ||
                std::none_of(segs.begin(), segs.end(), [&](const Segment& s) { return same(s, a, b); }))
                segs.push_back({a, b, k});
        }

    auto mean_rounded = [&](const std::vector<Point>& ps) {
        Point c{0, 0};
        for (const Point& p : ps) { c.x += p.x; c.y += p.y; }
        round_to_grid({c.x / ps.size(), c.y / ps.size()}, tx, ty, bits, i, j);
    };

    // 1. Junctions: pieces meeting or crossing.
    if (piece_ids.size() > 1 && segs.size() <= kMaxJunctionSegments) {
        // Where pieces share an end point they meet only if a third segment leaves it: two
        // are one boundary going on (a shared side ending, or a polyline given in parts).
        auto branches = [&](Point v) {
            return std::count_if(segs.begin(), segs.end(), [&](const Segment& s) { return s.a == v || s.b == v; });
        };
        std::vector<Point> meets;
        Point x;
        for (std::size_t a = 0; a < segs.size(); ++a)
            for (std::size_t b = a + 1; b < segs.size(); ++b)
                if (segs[a].piece != segs[b].piece && intersect(segs[a].a, segs[a].b, segs[b].a, segs[b].b, x)) {
                    const bool shared_end = (x == segs[a].a || x == segs[a].b) && (x == segs[b].a || x == segs[b].b);
                    if (!shared_end || branches(x) >= 3) meets.push_back(x);
                }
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
        round_to_grid(*corner, tx, ty, bits, i, j);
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

    // The target lies on the pieces, so the grid points a couple of steps around its
    // nearest one hold the best: the search costs the same on every grid.
    int i0, j0;
    round_to_grid(target, tx, ty, bits, i0, j0);
    i = i0;
    j = j0;
    double best = std::numeric_limits<double>::infinity();
    for (int di = -2; di <= 2; ++di)
        for (int dj = -2; dj <= 2; ++dj) {
            const int ci = i0 + di, cj = j0 + dj;
            if (ci < 0 || cj < 0 || ci >= Code::steps(bits) || cj >= Code::steps(bits)) continue;
            const Point g = grid_point(tx, ty, ci, cj, bits);
            double d = std::numeric_limits<double>::infinity();
            for (const Segment& s : segs) d = std::min(d, dist_to_segment(g, s.a, s.b));
            if (segs.empty()) d = 0;
            const double score = d + kTargetWeight * dist(g, target);
            // Ties go to the grid point nearest the target, so exact input comes back.
            if (score < best || (score == best && dist(g, target) < dist(grid_point(tx, ty, i, j, bits), target))) {
                best = score;
                i = ci;
                j = cj;
            }
        }
    return true;
}

namespace {

// Second pass over the free points: a point chosen on a curve lets the chords to its
// neighbours cut inside the curve; moving it an eighth of a sample or two (then finer),
// judged by the largest distance between input and stored boundary around the tile,
// balances the two.
//
// Tiles are visited in row-major order, each seeing the moves already made before it (a
// Gauss-Seidel sweep). A tile's cost reads the points of tiles at most 2 steps away
// (Manhattan), so tile rows can be refined concurrently as a wavefront: a row's tile at
// column x waits until the row above has passed column x + 1. The result is the same as a
// single thread's.
class PointRefiner {
public:
    PointRefiner(CodeGrid& codes, const std::vector<TilePieces>& tiles, const std::vector<std::size_t>& order,
                 const std::vector<Piece>& pieces, const std::vector<PiecePoint>& points)
        : w_(codes.width()), h_(codes.height()), codes_(codes), tiles_(tiles), order_(order), pieces_(pieces),
          points_(points) {
        // tiles_ is sorted by tile, so each tile row is one range of it.
        row_begin_.assign(std::size_t(h_ - 1) + 1, 0);
        for (const TilePieces& t : tiles_) ++row_begin_[std::size_t(t.tile / (w_ - 1)) + 1];
        for (std::size_t y = 0; y + 1 < row_begin_.size(); ++y) row_begin_[y + 1] += row_begin_[y];
    }

    void run(int sweeps, int threads) {
        const std::size_t rows = std::size_t(h_ - 1);
        const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(resolve_threads(threads), rows));
        moved_before_.assign(tiles_.size(), 0);
        moved_now_.assign(tiles_.size(), 0);
        for (int sweep = 0; sweep < sweeps; ++sweep) {
            sweep_ = sweep;
            std::swap(moved_before_, moved_now_);
            std::fill(moved_now_.begin(), moved_now_.end(), 0);
            // progress[y]: row y is done left of this column and has seen row y - 1 past it.
            std::vector<std::atomic<int>> progress(rows);
            for (auto& p : progress) p.store(-1, std::memory_order_relaxed);
            std::atomic<bool> abandoned{false};
            parallel_for(0, workers, int(workers), 1, [&](std::size_t first, std::size_t last) {
                // Worker w refines the rows y with y % workers == w; one given several
                // takes them in row order, so it never waits on a row it has yet to do.
                try {
                    Scratch scratch;
                    for (std::size_t y = 0; y < rows; ++y)
                        if (y % workers >= first && y % workers < last &&
                            !refine_row(y, progress, abandoned, scratch))
                            return;
                } catch (...) {
                    // The others stop at their next wait instead of waiting for ever (or
                    // running on past rows nobody finishes); parallel_for rethrows.
                    abandoned.store(true, std::memory_order_release);
                    throw;
                }
            });
        }
    }

private:
    // Tiles whose stored boundary is this close to the input, in grid steps, stay as they
    // are (0.07 sample on the paper's 1/8 grid).
    static constexpr double kGoodEnoughSteps = 0.56;
    static constexpr double kMaxOffset = 0.1;
    static constexpr std::size_t kMaxPieces = 3;
    static constexpr double kStep = 1.0 / 16.0;
    static constexpr int kRowDone = std::numeric_limits<int>::max();
    static constexpr double kInf = std::numeric_limits<double>::infinity();

    using Segment = std::pair<Point, Point>;

    // A cut side of the tile being refined: where its stored segment goes, and (when it
    // leads to a tile rather than out of the grid) that tile's input and stored boundary.
    struct Side {
        Point to;                      // the far end of the stored segment, or of the exit
        bool exit;                     // an exit at the grid's edge, moving with the point
        int exit_axis;                 // exits: 0 keeps x (top, bottom), 1 keeps y (left, right)
        std::vector<Segment> input;    // the across tile's input segments
        std::vector<Point> samples;    // points along them, kStep apart
        std::vector<double> fixed2;    // per sample: squared distance to the across tile's
                                       // stored segments that do not end at the moving point
    };

    // The cost's first checks per tile (Scratch::witnesses), and "none" for an index.
    static constexpr int kWitnesses = 4;
    static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

    // Buffers for one tile, reused from tile to tile.
    struct Scratch {
        std::vector<Segment> input;   // the tile's own input segments
        std::vector<Point> samples;   // points along them
        Side sides[4];
        int side_count = 0;
        std::vector<Segment> across_stored;
        // Where the largest distances of the last costs were found: a neighbour's input
        // sample (side, index) or one of the tile's own (side -1, index).
        struct Witness {
            int side;
            std::size_t index;
        };
        Witness witnesses[kWitnesses];
        int witness_count = 0, next_witness = 0;
    };

    int w_, h_;
    CodeGrid& codes_;
    const std::vector<TilePieces>& tiles_;
    const std::vector<std::size_t>& order_;
    const std::vector<Piece>& pieces_;
    const std::vector<PiecePoint>& points_;
    std::vector<std::size_t> row_begin_;
    // Per tile of tiles_: whether its point moved in the last sweep and in this one.
    std::vector<std::uint8_t> moved_before_, moved_now_;
    int sweep_ = 0;

    bool cut_h(int x, int y) const { return !codes_.code(x, y).h_intact(); }
    bool cut_v(int x, int y) const { return !codes_.code(x, y).v_intact(); }
    Point point_of(int tx, int ty) const {
        const Code c = codes_.code(tx, ty);
        return {tx + c.xp(), ty + c.yp()};
    }

    // False when another worker failed: the sweep is abandoned.
    static bool wait_until_past(const std::atomic<int>& row_progress, int column,
                                const std::atomic<bool>& abandoned) {
        while (row_progress.load(std::memory_order_acquire) <= column) {
            if (abandoned.load(std::memory_order_acquire)) return false;
            std::this_thread::yield();
        }
        return true;
    }

    bool refine_row(std::size_t y, std::vector<std::atomic<int>>& progress,
                    const std::atomic<bool>& abandoned, Scratch& scratch) {
        static const std::atomic<int> kAbove{kRowDone};
        const std::atomic<int>& above = y > 0 ? progress[y - 1] : kAbove;
        for (std::size_t k = row_begin_[y]; k < row_begin_[y + 1]; ++k) {
            const TilePieces& t = tiles_[k];
            if (!refinable(t)) continue;
            const int tx = int(t.tile % (w_ - 1));
            if (!wait_until_past(above, tx + 1, abandoned)) return false;
            progress[y].store(tx, std::memory_order_release);
            if (sweep_ == 0 || !settled(k)) moved_now_[k] = refine_tile(t, scratch);
        }
        if (!wait_until_past(above, kRowDone - 1, abandoned)) return false;
        progress[y].store(kRowDone, std::memory_order_release);
        return true;
    }

    // Free points of curves, not of tangles: at most kMaxPieces pieces, and not two or more
    // boundaries crossing the tile on all four sides, whose one shared point no move mends
    // (a checkerboard mask has them everywhere, at several times the cost).
    bool refinable(const TilePieces& t) const {
        if (!t.free || t.end - t.begin > kMaxPieces) return false;
        const int tx = int(t.tile % (w_ - 1)), ty = int(t.tile / (w_ - 1));
        return t.end - t.begin < 2 || tile_cut_sides(codes_, tx, ty) != 0xFu;
    }

    // Where tile (tx, ty) is in tiles_, or kNone.
    std::size_t index_of(int tx, int ty) const {
        if (tx < 0 || ty < 0 || tx >= w_ - 1 || ty >= h_ - 1) return kNone;
        const long long tile = static_cast<long long>(ty) * (w_ - 1) + tx;
        const auto first = tiles_.begin() + std::ptrdiff_t(row_begin_[std::size_t(ty)]);
        const auto last = tiles_.begin() + std::ptrdiff_t(row_begin_[std::size_t(ty) + 1]);
        const auto it =
            std::lower_bound(first, last, tile, [](const TilePieces& t, long long v) { return t.tile < v; });
        return it != last && it->tile == tile ? std::size_t(it - tiles_.begin()) : kNone;
    }

    // True when refining tile k again would give what its last visit gave: it did not move
    // then, and no point its cost reads (tiles up to 2 steps away) has moved since: those
    // after it in the last sweep, those before it in this one (done, by the wavefront).
    bool settled(std::size_t k) const {
        if (moved_before_[k]) return false;
        const int tx = int(tiles_[k].tile % (w_ - 1)), ty = int(tiles_[k].tile / (w_ - 1));
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = std::abs(dy) - 2; dx <= 2 - std::abs(dy); ++dx) {
                if (!dx && !dy) continue;
                const std::size_t n = index_of(tx + dx, ty + dy);
                if (n != kNone && (n > k ? moved_before_[n] : moved_now_[n])) return false;
            }
        return true;
    }

    // The tile's input segments, appended to segs.
    void input_of(long long tile, std::vector<Segment>& segs) const {
        const std::size_t at = index_of(int(tile % (w_ - 1)), int(tile / (w_ - 1)));
        if (at == kNone) return;
        for (std::size_t k = tiles_[at].begin; k < tiles_[at].end; ++k) {
            const Piece& pc = pieces_[order_[k]];
            for (std::size_t m = pc.begin; m + 1 < pc.end; ++m) segs.emplace_back(points_[m].p, points_[m + 1].p);
        }
    }

    template <class F>
    static void along(Point a, Point b, F&& f) {
        const int n = std::max(1, static_cast<int>(std::ceil(dist(a, b) / kStep)));
        for (int k = 0; k <= n; ++k) f(lerp(a, b, double(k) / n));
    }

    static void sample(const std::vector<Segment>& segs, std::vector<Point>& out) {
        out.clear();
        for (const Segment& s : segs) along(s.first, s.second, [&](Point p) { out.push_back(p); });
    }

    // min(d2, squared distance from p to the nearest of segs); stops once at most floor2.
    static double nearest2(Point p, const std::vector<Segment>& segs, double d2, double floor2 = -1) {
        for (const Segment& s : segs) {
            if (d2 <= floor2) break;
            d2 = std::min(d2, dist2_to_segment(p, s.first, s.second));
        }
        return d2;
    }

    // Gathers what the tile's cost needs and does not change while its point moves: its
    // input and its neighbours', their sample points, and the neighbours' distances to
    // their other stored segments.
    void prepare(long long tile, Scratch& sc) const {
        const int tx = int(tile % (w_ - 1)), ty = int(tile / (w_ - 1));
        const long long tiles_x = w_ - 1;
        sc.witness_count = sc.next_witness = 0;
        sc.input.clear();
        input_of(tile, sc.input);
        sample(sc.input, sc.samples);
        sc.side_count = 0;
        auto add_tile = [&](int nx, int ny) {
            Side& s = sc.sides[sc.side_count++];
            s.to = point_of(nx, ny);
            s.exit = false;
            s.input.clear();
            input_of(static_cast<long long>(ny) * tiles_x + nx, s.input);
            sample(s.input, s.samples);
            stored_except(nx, ny, tx, ty, sc.across_stored);
            s.fixed2.resize(s.samples.size());
            for (std::size_t i = 0; i < s.samples.size(); ++i) s.fixed2[i] = nearest2(s.samples[i], sc.across_stored, kInf);
        };
        auto add_exit = [&](Point to, int axis) {
            Side& s = sc.sides[sc.side_count++];
            s.to = to;
            s.exit = true;
            s.exit_axis = axis;
        };
        if (cut_h(tx, ty)) ty > 0 ? add_tile(tx, ty - 1) : add_exit({0.0, 0.0}, 0);
        if (cut_v(tx + 1, ty)) tx + 1 < w_ - 1 ? add_tile(tx + 1, ty) : add_exit({double(tx + 1), 0.0}, 1);
        if (cut_h(tx, ty + 1)) ty + 1 < h_ - 1 ? add_tile(tx, ty + 1) : add_exit({0.0, double(ty + 1)}, 0);
        if (cut_v(tx, ty)) tx > 0 ? add_tile(tx - 1, ty) : add_exit({0.0, 0.0}, 1);
    }

    // The stored segments of tile (tx, ty) other than the one to tile (skip_x, skip_y).
    void stored_except(int tx, int ty, int skip_x, int skip_y, std::vector<Segment>& segs) const {
        segs.clear();
        const Point p = point_of(tx, ty);
        auto add = [&](int nx, int ny) {
            if (nx != skip_x || ny != skip_y) segs.emplace_back(p, point_of(nx, ny));
        };
        auto exit = [&](Point to) { segs.emplace_back(p, to); };
        if (cut_h(tx, ty)) ty > 0 ? add(tx, ty - 1) : exit({p.x, 0.0});
        if (cut_v(tx + 1, ty)) tx + 1 < w_ - 1 ? add(tx + 1, ty) : exit({double(tx + 1), p.y});
        if (cut_h(tx, ty + 1)) ty + 1 < h_ - 1 ? add(tx, ty + 1) : exit({p.x, double(ty + 1)});
        if (cut_v(tx, ty)) tx > 0 ? add(tx - 1, ty) : exit({0.0, p.y});
    }

    // The far end of side s's stored segment with the tile's point at g.
    static Point far_end(const Side& s, Point g) {
        if (!s.exit) return s.to;
        return s.exit_axis == 0 ? Point{g.x, s.to.y} : Point{s.to.x, g.y};
    }

    // The largest distance between input and stored boundary around the tile with its
    // point at g: its input against its stored segments, each stored segment against the
    // input on both its tiles, and each neighbour's input against its stored segments.
    // Stops early once that reaches `limit`, returning a value at least `limit`.
    double cost(Scratch& sc, Point g, double limit) const {
        // The input samples' distances, which a moving point changes.
        auto across2 = [&](int k, std::size_t i) {
            const Side& s = sc.sides[k];
            return std::min(s.fixed2[i], dist2_to_segment(s.samples[i], s.to, g));
        };
        auto own2 = [&](std::size_t i, double floor2) {
            double d2 = kInf;
            for (int k = 0; k < sc.side_count && d2 > floor2; ++k)
                d2 = std::min(d2, dist2_to_segment(sc.samples[i], g, far_end(sc.sides[k], g)));
            return d2;
        };
        // The samples that set the last costs first: where the point cannot mend the error
        // (a tangle, a checkerboard) the candidates fail there at once. Each is a lower
        // bound, so the result is what the full search gives.
        if (limit < kInf)
            for (int w = 0; w < sc.witness_count; ++w) {
                const Scratch::Witness& at = sc.witnesses[w];
                const double d2 = at.side >= 0 ? across2(at.side, at.index) : own2(at.index, -1);
                if (std::sqrt(d2) >= limit) return std::sqrt(d2);
            }
        double worst2 = 0;
        Scratch::Witness worst{-1, kNone};
        // Takes in one more squared distance (of input sample `index` beside `side`, -1 the
        // tile's own, npos a stored segment's); true once the largest reaches the limit.
        auto reached = [&](double d2, int side, std::size_t index) {
            if (!(d2 > worst2)) return false;
            worst2 = d2;
            worst = {side, index};
            return std::sqrt(worst2) >= limit;
        };
        // Keeps where this cost was set among the witnesses, replacing the oldest.
        auto witness = [&] {
            if (worst.index == kNone) return;
            for (int w = 0; w < sc.witness_count; ++w)
                if (sc.witnesses[w].side == worst.side && sc.witnesses[w].index == worst.index) return;
            sc.witnesses[sc.next_witness] = worst;
            sc.next_witness = (sc.next_witness + 1) % kWitnesses;
            sc.witness_count = std::min(sc.witness_count + 1, kWitnesses);
        };
        // Cheapest first: the neighbours' input, then the tile's own, then the stored segments.
        for (int k = 0; k < sc.side_count; ++k) {
            if (sc.sides[k].exit) continue;
            for (std::size_t i = 0; i < sc.sides[k].samples.size(); ++i)
                if (reached(across2(k, i), k, i)) return witness(), std::sqrt(worst2);
        }
        for (std::size_t i = 0; i < sc.samples.size(); ++i)
            if (reached(own2(i, worst2), -1, i)) return witness(), std::sqrt(worst2);
        for (int k = 0; k < sc.side_count; ++k) {
            const Side& s = sc.sides[k];
            const Point to = far_end(s, g);
            const int n = std::max(1, static_cast<int>(std::ceil(dist(g, to) / kStep)));
            for (int m = 0; m <= n; ++m) {
                const Point p = lerp(g, to, double(m) / n);
                // A point no farther than the largest so far cannot change it.
                double d2 = nearest2(p, sc.input, kInf, worst2);
                if (!s.exit) d2 = nearest2(p, s.input, d2, worst2);
                if (reached(d2, -1, kNone)) return witness(), std::sqrt(worst2);
            }
        }
        return witness(), std::sqrt(worst2);
    }

    // Returns whether the point moved.
    bool refine_tile(const TilePieces& t, Scratch& sc) {
        const int tx = int(t.tile % (w_ - 1)), ty = int(t.tile / (w_ - 1));
        const Code code = codes_.code(tx, ty);
        const int p = code.point_bits, i0 = code.i(), j0 = code.j();
        // Moves of up to a quarter sample, in eighths of a sample on every grid, then on a
        // finer grid halving steps down to one grid step around the best (up to about 3/8
        // sample in all): the search costs about the same however fine the grid.
        const int stride = Code::steps(p) / Code::steps(Code::kPaperPointBits);
        prepare(t.tile, sc);
        const double now = cost(sc, grid_point(tx, ty, i0, j0, p), kInf);
        if (now <= kGoodEnoughSteps / Code::steps(p)) return false;
        double best = now - 1e-9;
        int bi = i0, bj = j0;
        auto consider = [&](int ci, int cj) {
            if (ci < 0 || cj < 0 || ci >= Code::steps(p) || cj >= Code::steps(p)) return;
            const Point g = grid_point(tx, ty, ci, cj, p);
            if (std::sqrt(nearest2(g, sc.input, kInf)) > kMaxOffset) return;  // stays on the curve
            const double c = cost(sc, g, best);
            if (c < best) {
                best = c;
                bi = ci;
                bj = cj;
            }
        };
        if (now > kGoodEnoughSteps / Code::steps(Code::kPaperPointBits))
            for (int di = -2; di <= 2; ++di)
                for (int dj = -2; dj <= 2; ++dj)
                    if (di || dj) consider(i0 + di * stride, j0 + dj * stride);
        for (int step = stride / 2; step >= 1; step /= 2) {
            const int ci = bi, cj = bj;
            for (int di = -1; di <= 1; ++di)
                for (int dj = -1; dj <= 1; ++dj)
                    if (di || dj) consider(ci + di * step, cj + dj * step);
        }
        codes_.set_code(tx, ty, code.with_point(bi, bj));
        return bi != i0 || bj != j0;
    }
};

}  // namespace

void refine_points(CodeGrid& codes, const std::vector<TilePieces>& tiles, const std::vector<std::size_t>& order,
                   const std::vector<Piece>& pieces, const std::vector<PiecePoint>& points, int sweeps,
                   int threads) {
    PointRefiner(codes, tiles, order, pieces, points).run(sweeps, threads);
}

}  // namespace bixels::raster
