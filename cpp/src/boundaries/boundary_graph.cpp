#include "bixels/boundary_graph.hpp"

#include <cstddef>

#include "bixels/tile.hpp"

namespace bixels {

std::vector<Polyline> chain_polylines(const PointGraph& graph) {
    const std::size_t n = graph.nodes.size();
    // Incidence lists, compressed.
    std::vector<std::size_t> start(n + 1, 0);
    for (const auto& e : graph.edges) {
        ++start[std::size_t(e.first) + 1];
        ++start[std::size_t(e.second) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
    std::vector<std::size_t> incident(start[n]);
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t e = 0; e < graph.edges.size(); ++e) {
        incident[fill[std::size_t(graph.edges[e].first)]++] = e;
        incident[fill[std::size_t(graph.edges[e].second)]++] = e;
    }
    auto degree = [&](std::size_t v) { return start[v + 1] - start[v]; };
    auto other = [&](std::size_t e, std::size_t v) {
        const auto& ed = graph.edges[e];
        return std::size_t(ed.first) == v ? std::size_t(ed.second) : std::size_t(ed.first);
    };
    std::vector<char> used(graph.edges.size(), 0);

    // From node v along edge e until a node that is not a plain link of the chain.
    auto follow = [&](std::size_t v, std::size_t e) {
        Polyline line{graph.nodes[v]};
        while (true) {
            used[e] = 1;
            v = other(e, v);
            line.push_back(graph.nodes[v]);
            if (degree(v) != 2) break;
            std::size_t next = incident[start[v]] == e ? incident[start[v] + 1] : incident[start[v]];
            if (used[next]) break;  // back where a cycle started
            e = next;
        }
        return line;
    };

    std::vector<Polyline> out;
    for (std::size_t v = 0; v < n; ++v)
        if (degree(v) != 2)
            for (std::size_t k = start[v]; k < start[v + 1]; ++k)
                if (!used[incident[k]]) out.push_back(follow(v, incident[k]));
    for (std::size_t v = 0; v < n; ++v)
        for (std::size_t k = start[v]; k < start[v + 1]; ++k)
            if (!used[incident[k]]) out.push_back(follow(v, incident[k]));
    return out;
}

PointGraph boundary_graph(const CodeGrid& img) {
    PointGraph g;
    const int w = img.width(), h = img.height();
    if (w < 2 || h < 2) return g;
    const int tiles_x = w - 1, tiles_y = h - 1;
    std::vector<int> node(std::size_t(tiles_x) * tiles_y, -1);
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            if (!tile_has_cut(img, tx, ty)) continue;
            node[std::size_t(ty) * tiles_x + tx] = int(g.nodes.size());
            const Code c = img.code(tx, ty);
            g.nodes.push_back({tx + c.xp(), ty + c.yp()});
        }
    auto exit = [&](int from, Point to) {
        g.edges.emplace_back(from, int(g.nodes.size()));
        g.nodes.push_back(to);
    };
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            const std::size_t t = std::size_t(ty) * tiles_x + tx;
            const int v = node[t];
            if (v < 0) continue;
            const unsigned cut = tile_cut_sides(img, tx, ty);
            const Point p = g.nodes[std::size_t(v)];
            if (cut & (1u << kAB) && ty == 0) exit(v, {p.x, -0.5});
            if (cut & (1u << kDA) && tx == 0) exit(v, {-0.5, p.y});
            if (cut & (1u << kBC)) {
                if (tx + 1 < tiles_x) g.edges.emplace_back(v, node[t + 1]);
                else exit(v, {w - 0.5, p.y});
            }
            if (cut & (1u << kCD)) {
                if (ty + 1 < tiles_y) g.edges.emplace_back(v, node[t + tiles_x]);
                else exit(v, {p.x, h - 0.5});
            }
        }
    return g;
}

std::vector<Polyline> boundary_polylines(const Image& img) { return chain_polylines(boundary_graph(img)); }

}  // namespace bixels
