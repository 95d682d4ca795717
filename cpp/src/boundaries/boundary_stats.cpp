#include "bixels/boundary_stats.hpp"

#include <vector>

#include "bixels/tile.hpp"
#include "detail/union_find.hpp"

namespace bixels {

BoundaryStats boundary_stats(const PointGraph& graph, const CodeGrid& codes) {
    BoundaryStats s;
    const int tw = codes.width() - 1, th = codes.height() - 1;
    if (tw < 1 || th < 1) return s;
    s.tiles = std::int64_t(tw) * th;
    // Tiles' points lie inside the tile grid; exits on the image's outer edge, beyond it.
    std::vector<char> exit(graph.nodes.size());
    for (std::size_t v = 0; v < graph.nodes.size(); ++v) {
        const Point p = graph.nodes[v];
        exit[v] = p.x < 0 || p.y < 0 || p.x > tw || p.y > th;
    }
    std::vector<int> degree(graph.nodes.size(), 0);
    UnionFind pieces(graph.nodes.size());  // the connected pieces of the points and inner segments
    std::int64_t inner_segments = 0;
    for (const auto& [a, b] : graph.edges) {
        ++degree[std::size_t(a)];
        ++degree[std::size_t(b)];
        if (exit[std::size_t(a)] || exit[std::size_t(b)]) {
            ++s.edge_exits;
        } else {
            pieces.join(std::size_t(a), std::size_t(b));
            ++inner_segments;
        }
    }
    s.segments = std::int64_t(graph.edges.size());
    std::int64_t roots = 0;
    for (std::size_t v = 0; v < graph.nodes.size(); ++v) {
        if (exit[v]) continue;
        ++s.points;
        s.junctions += is_junction(degree[v]);
        s.dangling_ends += is_dangling_end(degree[v]);
        roots += pieces.find(v) == v;
    }
    // Cycle rank of the graph of points and inner segments: E - V + pieces.
    s.closed_loops = inner_segments - s.points + roots;
    return s;
}

BoundaryStats boundary_stats(const CodeGrid& codes) { return boundary_stats(boundary_graph(codes), codes); }

}  // namespace bixels
