#include "bixels/tile.hpp"

#include <limits>

namespace bixels {

namespace {

// Where the straight segment from this tile's point (bx, by) to the neighbour tile's point
// (nx, ny), both tile-local, meets the line u = edge on one axis; returns the other axis.
// The fraction lies in (0, 1) because both points are strictly inside their tiles.
double cross_at(double b_along, double b_across, double n_along, double n_across, double edge) {
    const double t = (edge - b_across) / (n_across - b_across);
    return b_along + t * (n_along - b_along);
}

}  // namespace

TileGeometry tile_geometry(const CodeGrid& img, int tx, int ty) {
    TileGeometry g;
    g.cut_sides = tile_cut_sides(img, tx, ty);
    if (!g.cut_sides) return g;
    g.cut_count = cut_side_count(g.cut_sides);
    bool cut[4];
    for (int s = 0; s < 4; ++s) cut[s] = g.cut_sides & (1u << s);

    const Code own = img.code(tx, ty);
    g.bpx = own.xp();
    g.bpy = own.yp();
    const int last_tx = img.width() - 2, last_ty = img.height() - 2;

    // Each cut side: the segment towards the neighbour tile's point, or, where the
    // neighbour lies outside the tile grid, straight out perpendicular to the side.
    if (cut[kAB]) {
        double cx = g.bpx;
        if (ty > 0) {
            const Code n = img.code(tx, ty - 1);
            cx = cross_at(g.bpx, g.bpy, n.xp(), n.yp() - 1.0, 0.0);
        }
        g.crossing[kAB] = cx;
    }
    if (cut[kBC]) {
        double cy = g.bpy;
        if (tx < last_tx) {
            const Code n = img.code(tx + 1, ty);
            cy = cross_at(g.bpy, g.bpx, n.yp(), n.xp() + 1.0, 1.0);
        }
        g.crossing[kBC] = 1.0 + cy;
    }
    if (cut[kCD]) {
        double cx = g.bpx;
        if (ty < last_ty) {
            const Code n = img.code(tx, ty + 1);
            cx = cross_at(g.bpx, g.bpy, n.xp(), n.yp() + 1.0, 1.0);
        }
        g.crossing[kCD] = 2.0 + (1.0 - cx);
    }
    if (cut[kDA]) {
        double cy = g.bpy;
        if (tx > 0) {
            const Code n = img.code(tx - 1, ty);
            cy = cross_at(g.bpy, g.bpx, n.yp(), n.xp() - 1.0, 0.0);
        }
        g.crossing[kDA] = 3.0 + (1.0 - cy);
    }
    return g;
}

void perimeter_point(double s, double& dx, double& dy) {
    if (s < 1.0) { dx = s; dy = 0.0; }
    else if (s < 2.0) { dx = 1.0; dy = s - 1.0; }
    else if (s < 3.0) { dx = 1.0 - (s - 2.0); dy = 1.0; }
    else { dx = 0.0; dy = 1.0 - (s - 3.0); }
}

namespace {

// Perimeter parameter where the ray from the boundary point through (dx, dy) leaves the
// tile. The tile is convex and holds the point, so this orders directions like an angle.
double exit_parameter(const TileGeometry& g, double dx, double dy) {
    const double ddx = dx - g.bpx, ddy = dy - g.bpy;
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double tx = ddx > 0 ? (1.0 - g.bpx) / ddx : (ddx < 0 ? -g.bpx / ddx : inf);
    const double ty = ddy > 0 ? (1.0 - g.bpy) / ddy : (ddy < 0 ? -g.bpy / ddy : inf);
    if (tx == inf && ty == inf) return 0.0;  // the boundary point itself: any region will do
    if (tx < ty) {
        const double y = g.bpy + ddy * tx;
        return ddx > 0 ? 1.0 + y : 3.0 + (1.0 - y);
    }
    const double x = g.bpx + ddx * ty;
    return ddy > 0 ? 2.0 + (1.0 - x) : x;
}

bool in_near_half(const TileGeometry& g, int side, double dx, double dy) {
    switch (side) {
        case kAB: return dy < g.bpy;
        case kBC: return dx > g.bpx;
        case kCD: return dy > g.bpy;
        default: return dx < g.bpx;
    }
}

}  // namespace

Region region_at(const TileGeometry& g, double dx, double dy) {
    Region r;
    if (g.cut_count == 0) return r;
    const double s = exit_parameter(g, dx, dy);

    if (is_dangling_end(g.cut_count)) {
        // A dangling end: the joint line through the point, parallel to the cut side,
        // leaves the far half whole; the near half splits at the segment.
        int side = 0;
        while (!(g.cut_sides & (1u << side))) ++side;
        if (!in_near_half(g, side, dx, dy)) return r;
        // Parameters relative to the side start, in [-1, 3): the near half spans (-1, 2).
        auto rel = [side](double p) {
            double q = p - side;
            if (q < -1.0) q += 4.0;
            if (q >= 3.0) q -= 4.0;
            return q;
        };
        r.dangling = true;
        r.side = side;
        r.corner = rel(s) < rel(g.crossing[side]) ? side : (side + 1) % 4;
        r.corners = 1u << r.corner;
        return r;
    }

    // Sectors around the point, between consecutive crossings in walk order.
    double c[4];
    int n = 0;
    for (int side = 0; side < 4; ++side)
        if (g.cut_sides & (1u << side)) c[n++] = g.crossing[side];
    int k = n - 1;  // before the first crossing: the sector that wraps past A
    for (int i = 0; i < n; ++i)
        if (c[i] <= s) k = i;
    const double lo = c[k];
    const double hi = k + 1 < n ? c[k + 1] : c[0] + 4.0;
    r.corners = 0;
    for (int corner = 0; corner < 4; ++corner) {
        const double p = corner < lo ? corner + 4.0 : corner;
        if (p > lo && p < hi) r.corners |= 1u << corner;
    }
    return r;
}

}  // namespace bixels
