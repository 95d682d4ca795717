#include "boundaries/corners.hpp"

#include <algorithm>
#include <cmath>

namespace bixels::corners {

namespace {

constexpr double kMaxCut = 4.0;  // px of path between the arms: a corner pixel's chord, and its neighbours' the corner bends
constexpr int kJudged = 2;       // points of each arm the judge sees
constexpr double kMaxCosine = 0.866;  // arms' directions at least 30 degrees apart
// px an arm's last point may lie past the crossing: a side 0.1 px inside a pixel side has a
// pure pixel next to its corner pixel, whose chords then run on to the corner or past it.
// That point is replaced by the corner.
constexpr double kMaxOvershoot = 0.5;
constexpr double kMinRest = 1.0;  // px: an arm's rest this long tells the line its bent end goes back on

double distance(Point p, Point q) { return std::hypot(p.x - q.x, p.y - q.y); }

// Maximal straight pieces [first, last] of an open polyline, greedily from its start; a
// piece shares its last point with the next one's first.
struct Piece {
    std::size_t first, last;
};

std::vector<Piece> straight_pieces(const Polyline& v) {
    std::vector<Piece> pieces;
    for (std::size_t a = 0; a + 1 < v.size();) {
        std::size_t b = a + 1;
        while (b + 1 < v.size() && straight(&v[a], b + 2 - a)) ++b;
        pieces.push_back({a, b});
        a = b;
    }
    return pieces;
}

double path_length(const Polyline& v, std::size_t a, std::size_t b) {
    double length = 0;
    for (std::size_t k = a; k < b; ++k) length += distance(v[k], v[k + 1]);
    return length;
}

// The point of the line through a and b nearest p.
Point onto_line(Point p, Point a, Point b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy);
    return {a.x + t * dx, a.y + t * dy};
}

// An arm's end as the corner takes it: the last chord bends towards the corner (its
// pixel's block holds the corner's other side), so the end is put back on the line of the
// rest of the arm, where that rest is long enough to tell it (`end` and `rest` are the
// arm's last and last but one points, `far` its other end).
Point arm_end(const Polyline& v, std::size_t far, std::size_t rest, std::size_t end) {
    if (rest == far || distance(v[far], v[rest]) < kMinRest) return v[end];
    return onto_line(v[end], v[far], v[rest]);
}

// Whether the judge takes the cut between v[last] and v[next] (arms [first, last] and
// [next, next_last]) replaced by a corner at `at`, which it may move. The arms end at
// `last_end` and `next_end` (in place of v[last] and v[next]), or at the corner where it
// is `overshot` (past the crossing).
bool judged_sharp(const Polyline& v, std::size_t first, std::size_t last, std::size_t next, std::size_t next_last,
                  Point last_end, Point next_end, bool last_overshot, bool next_overshot, Point& at,
                  const Judge& judge) {
    constexpr int kRoom = 16;
    Point cut[kRoom], sharp[kRoom];
    int nc = 0, ns = 0, corner = 0;
    const std::size_t from = last + 1 >= first + kJudged ? last + 1 - kJudged : first;
    const std::size_t to = std::min(next_last, next + kJudged - 1);
    if (to - from + 1 > kRoom) return false;
    for (std::size_t k = from; k <= to; ++k) {
        cut[nc++] = v[k];
        const bool replaced = (k == last && last_overshot) || (k == next && next_overshot);
        if ((k <= last || k >= next) && !replaced) sharp[ns++] = k == last ? last_end : k == next ? next_end : v[k];
        if (k == last) corner = ns, sharp[ns++] = at;
    }
    if (!judge(cut, nc, sharp, ns, corner)) return false;
    at = sharp[corner];
    return true;
}

void sharpen_open(Polyline& v, const Judge& judge) {
    const std::vector<Piece> pieces = straight_pieces(v);
    Polyline out;
    std::size_t copied = 0;  // points of v before this are in out
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const Piece arm = pieces[i];
        if (path_length(v, arm.first, arm.last) < kMinArm) continue;
        // The next long straight piece within kMaxCut of path.
        for (std::size_t j = i + 1; j < pieces.size(); ++j) {
            const Piece next = pieces[j];
            if (path_length(v, arm.last, next.first) > kMaxCut) break;
            if (path_length(v, next.first, next.last) < kMinArm) continue;
            if (next.first == arm.last) break;  // already a sharp corner
            const Point a0 = v[arm.first], b1 = v[next.last];
            const Point a1 = arm_end(v, arm.first, arm.last - 1, arm.last);
            const Point b0 = arm_end(v, next.last, next.first + 1, next.first);
            const double la = distance(a0, a1), lb = distance(b0, b1);
            const Point u{(a1.x - a0.x) / la, (a1.y - a0.y) / la}, w{(b0.x - b1.x) / lb, (b0.y - b1.y) / lb};
            Point at;
            if (!turns(u, w) || !crossing(a1, u, b0, w, kMaxReach, at, kMaxOvershoot)) break;
            const bool last_overshot = (at.x - a1.x) * u.x + (at.y - a1.y) * u.y <= 0;
            const bool next_overshot = (at.x - b0.x) * w.x + (at.y - b0.y) * w.y <= 0;
            if (!judged_sharp(v, arm.first, arm.last, next.first, next.last, a1, b0, last_overshot, next_overshot, at,
                              judge))
                break;
            out.insert(out.end(), v.begin() + std::ptrdiff_t(copied), v.begin() + std::ptrdiff_t(arm.last));
            if (!last_overshot) out.push_back(a1);
            out.push_back(at);
            if (!next_overshot) out.push_back(b0);
            copied = next.first + 1;
            i = j - 1;  // the next arm may turn a corner of its own
            break;
        }
    }
    if (!copied) return;
    out.insert(out.end(), v.begin() + std::ptrdiff_t(copied), v.end());
    v = std::move(out);
}

}  // namespace

bool straight(const Point* points, std::size_t count) {
    const Point a = points[0], b = points[count - 1];
    const double length = distance(a, b);
    if (!(length > 1e-9)) return false;
    const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length;
    for (std::size_t k = 1; k + 1 < count; ++k)
        if (std::abs(-uy * (points[k].x - a.x) + ux * (points[k].y - a.y)) > kStraight) return false;
    return true;
}

bool turns(Point u, Point w) { return -(u.x * w.x + u.y * w.y) <= kMaxCosine; }

bool crossing(Point a, Point u, Point b, Point w, double reach, Point& at, double behind) {
    // a + s u = b + t w.
    const double den = u.y * w.x - u.x * w.y;
    if (!(std::abs(den) > 1e-9)) return false;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double s = (dy * w.x - dx * w.y) / den, t = (u.x * dy - u.y * dx) / den;
    if (!(s > -behind && t > -behind && s <= reach && t <= reach)) return false;
    at = {a.x + s * u.x, a.y + s * u.y};
    return true;
}

void sharpen(Polyline& line, const Judge& judge) {
    if (line.size() < 4) return;
    const bool closed = line.front().x == line.back().x && line.front().y == line.back().y;
    if (!closed) return sharpen_open(line, judge);
    // Taken round from its straightest point, which no cut holds: straightest over two
    // points either side, as a chord split where it leaves a pixel is straight over one.
    const std::size_t n = line.size() - 1;
    std::size_t start = 0;
    double least = INFINITY;
    for (std::size_t k = 0; k < n; ++k) {
        double off = 0;
        for (std::size_t d = 1; d <= 2; ++d) {
            const Point p = line[(k + n - d) % n], q = line[k], r = line[(k + d) % n];
            const double length = distance(p, r);
            off = length > 1e-9 ? std::max(off, std::abs((r.x - p.x) * (q.y - p.y) - (r.y - p.y) * (q.x - p.x)) / length)
                                : INFINITY;
        }
        if (off < least) least = off, start = k;
    }
    Polyline round(line.begin() + std::ptrdiff_t(start), line.end() - 1);
    round.insert(round.end(), line.begin(), line.begin() + std::ptrdiff_t(start) + 1);
    sharpen_open(round, judge);
    line = std::move(round);
}

}  // namespace bixels::corners
