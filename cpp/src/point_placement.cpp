#include "point_placement.hpp"

#include <limits>
#include <unordered_map>

#include "bixels/code.hpp"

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

}  // namespace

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

namespace {

// Second pass over the free points: a point chosen on a curve lets the chords to its
// neighbours cut inside the curve; moving it a grid step or two, judged by the largest
// distance between input and stored boundary around the tile, balances the two.
class PointRefiner {
public:
    PointRefiner(int width, int height, std::vector<std::uint8_t>& codes, const std::vector<TilePieces>& tiles,
                 const std::vector<std::size_t>& order, const std::vector<Piece>& pieces,
                 const std::vector<PiecePoint>& points)
        : w_(width), h_(height), codes_(codes), tiles_(tiles), order_(order), pieces_(pieces), points_(points) {
        for (std::size_t k = 0; k < tiles_.size(); ++k) index_[tiles_[k].tile] = k;
    }

    void run(int sweeps) {
        for (int sweep = 0; sweep < sweeps; ++sweep)
            for (const TilePieces& t : tiles_) {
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
    const std::vector<TilePieces>& tiles_;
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
        const TilePieces& t = tiles_[it->second];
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

    double cost(const TilePieces& t, Point g) const {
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

}  // namespace

void refine_points(int width, int height, std::vector<std::uint8_t>& codes, const std::vector<TilePieces>& tiles,
                   const std::vector<std::size_t>& order, const std::vector<Piece>& pieces,
                   const std::vector<PiecePoint>& points, int sweeps) {
    PointRefiner(width, height, codes, tiles, order, pieces, points).run(sweeps);
}

}  // namespace bixels::raster
