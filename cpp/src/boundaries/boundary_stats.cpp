#include "bixels/boundary_stats.hpp"

#include <vector>

#include "bixels/tile.hpp"
#include "detail/union_find.hpp"

namespace bixels {

BoundaryStats boundary_stats(const Image& img) {
    BoundaryStats s;
    const int tw = img.width() - 1, th = img.height() - 1;
    if (tw < 1 || th < 1) return s;
    s.tiles = std::int64_t(tw) * th;
    auto tile = [tw](int tx, int ty) { return std::size_t(ty) * tw + tx; };
    UnionFind pieces(std::size_t(s.tiles));  // the connected pieces of the graph
    std::int64_t inner_segments = 0;

    // Each cut sample edge joins the two tiles that share it, or leaves the grid.
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            if (x + 1 < img.width() && !img.h_intact(x, y)) {  // between tiles (x, y-1), (x, y)
                ++s.segments;
                if (y == 0 || y == th) ++s.edge_exits;
                else { pieces.join(tile(x, y - 1), tile(x, y)); ++inner_segments; }
            }
            if (y + 1 < img.height() && !img.v_intact(x, y)) {  // between tiles (x-1, y), (x, y)
                ++s.segments;
                if (x == 0 || x == tw) ++s.edge_exits;
                else { pieces.join(tile(x - 1, y), tile(x, y)); ++inner_segments; }
            }
        }

    std::int64_t roots = 0;
    for (int ty = 0; ty < th; ++ty)
        for (int tx = 0; tx < tw; ++tx) {
            const int cuts = tile_geometry(img, tx, ty).cut_count;
            if (!cuts) continue;
            ++s.points;
            if (cuts == 1) ++s.dangling_ends;
            if (cuts >= 3) ++s.junctions;
            if (pieces.find(tile(tx, ty)) == tile(tx, ty)) ++roots;
        }
    // Cycle rank of the graph of points and inner segments: E - V + pieces.
    s.closed_loops = inner_segments - s.points + roots;
    return s;
}

}  // namespace bixels
