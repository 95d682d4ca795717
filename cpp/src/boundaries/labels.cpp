#include "bixels/labels.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bixels/boundary_graph.hpp"
#include "bixels/error.hpp"

namespace bixels {

namespace {

// Marching squares over a map, in map pixel coordinates. Field supplies, for 4-neighbour
// pixels p and q, differ(p, q) (a contour passes between them) and position(p, q) (where,
// as a fraction from p), and join(i, j, n, graph): the edges inside cell (i, j) among its
// side crossings n[4] (top, right, bottom, left; -1 where there is none).
template <class Field>
PointGraph contour_graph(const Field& field, int w, int h) {
    PointGraph g;
    auto node = [&](double x, double y) {
        g.nodes.push_back({x, y});
        return int(g.nodes.size()) - 1;
    };
    auto exit = [&](int from, double x, double y) { g.edges.emplace_back(from, node(x, y)); };
    // Crossings between horizontal neighbours of row j, and between rows j and j + 1.
    auto row_crossings = [&](int j, std::vector<int>& out) {
        out.assign(std::size_t(std::max(w - 1, 0)), -1);
        for (int i = 0; i + 1 < w; ++i) {
            if (!field.differ(i, j, i + 1, j)) continue;
            const int n = node(i + field.position(i, j, i + 1, j), j);
            out[std::size_t(i)] = n;
            if (j == 0) exit(n, g.nodes[std::size_t(n)].x, -0.5);
            if (j == h - 1) exit(n, g.nodes[std::size_t(n)].x, h - 0.5);
        }
    };
    auto column_crossings = [&](int j, std::vector<int>& out) {
        out.assign(std::size_t(w), -1);
        for (int i = 0; i < w; ++i) {
            if (!field.differ(i, j, i, j + 1)) continue;
            const int n = node(i, j + field.position(i, j, i, j + 1));
            out[std::size_t(i)] = n;
            if (i == 0) exit(n, -0.5, g.nodes[std::size_t(n)].y);
            if (i == w - 1) exit(n, w - 0.5, g.nodes[std::size_t(n)].y);
        }
    };
    std::vector<int> top, bottom, sides;
    row_crossings(0, top);
    for (int j = 0; j + 1 < h; ++j) {
        column_crossings(j, sides);
        row_crossings(j + 1, bottom);
        for (int i = 0; i + 1 < w; ++i) {
            const int n[4] = {top[std::size_t(i)], sides[std::size_t(i) + 1], bottom[std::size_t(i)],
                              sides[std::size_t(i)]};
            field.join(i, j, n, g);
        }
        std::swap(top, bottom);
    }
    return g;
}

// A finer map's contours step along its pixel grid; two passes of a [1 2 1] / 4 average
// take out most of the staircase (halving its error) while ends and junctions stay put.
void smooth(Polyline& line) {
    const bool closed = is_closed(line);
    const std::size_t n = line.size();
    if (n < 3) return;
    for (int pass = 0; pass < 2; ++pass) {
        Polyline prev = line;
        for (std::size_t k = 1; k + 1 < n; ++k) {
            line[k].x = (prev[k - 1].x + 2 * prev[k].x + prev[k + 1].x) / 4;
            line[k].y = (prev[k - 1].y + 2 * prev[k].y + prev[k + 1].y) / 4;
        }
        if (closed) {
            line[0].x = (prev[n - 2].x + 2 * prev[0].x + prev[1].x) / 4;
            line[0].y = (prev[n - 2].y + 2 * prev[0].y + prev[1].y) / 4;
            line[n - 1] = line[0];
        }
    }
}

std::vector<Polyline> to_samples(const PointGraph& g, int factor, bool smoothed) {
    std::vector<Polyline> lines = chain_polylines(g);
    if (smoothed)
        for (Polyline& line : lines) smooth(line);
    for (Polyline& line : lines)
        for (Point& p : line) {
            p.x = (p.x + 0.5) / factor - 0.5;
            p.y = (p.y + 0.5) / factor - 0.5;
        }
    return lines;
}

struct LabelField {
    const std::int64_t* labels;
    int w;
    std::int64_t at(int i, int j) const { return labels[std::size_t(j) * std::size_t(w) + std::size_t(i)]; }
    bool differ(int i0, int j0, int i1, int j1) const { return at(i0, j0) != at(i1, j1); }
    double position(int, int, int, int) const { return 0.5; }
    void join(int i, int j, const int n[4], PointGraph& g) const {
        int present[4], k = 0;
        for (int s = 0; s < 4; ++s)
            if (n[s] >= 0) present[k++] = n[s];
        if (k == 2) {
            g.edges.emplace_back(present[0], present[1]);
        } else if (k > 2) {  // three or four labels meet: at the cell's centre
            g.nodes.push_back({i + 0.5, j + 0.5});
            const int c = int(g.nodes.size()) - 1;
            for (int s = 0; s < k; ++s) g.edges.emplace_back(c, present[s]);
        }
    }
};

struct MaskField {
    const double* alpha;
    int w;
    double level;
    double at(int i, int j) const { return alpha[std::size_t(j) * std::size_t(w) + std::size_t(i)]; }
    bool inside(int i, int j) const { return at(i, j) >= level; }
    bool differ(int i0, int j0, int i1, int j1) const { return inside(i0, j0) != inside(i1, j1); }
    double position(int i0, int j0, int i1, int j1) const {
        // Kept off the pixel centres themselves, which the boundary may not pass through.
        const double a = at(i0, j0), b = at(i1, j1);
        return std::clamp((level - a) / (b - a), 1.0 / 1024, 1.0 - 1.0 / 1024);
    }
    void join(int i, int j, const int n[4], PointGraph& g) const {
        const int k = (n[0] >= 0) + (n[1] >= 0) + (n[2] >= 0) + (n[3] >= 0);
        if (k == 2) {
            int present[2], m = 0;
            for (int s = 0; s < 4; ++s)
                if (n[s] >= 0) present[m++] = n[s];
            g.edges.emplace_back(present[0], present[1]);
        } else if (k == 4) {  // a saddle: the centre's mean decides which corners join
            const double centre = (at(i, j) + at(i + 1, j) + at(i + 1, j + 1) + at(i, j + 1)) / 4;
            if (inside(i, j) != (centre >= level)) {  // corners A and C stand alone
                g.edges.emplace_back(n[3], n[0]);
                g.edges.emplace_back(n[1], n[2]);
            } else {
                g.edges.emplace_back(n[0], n[1]);
                g.edges.emplace_back(n[2], n[3]);
            }
        }
    }
};

void check_map(const char* what, int w, int h, int factor) {
    if (factor < 1) throw Error(std::string(what) + ": the resolution factor must be at least 1, got " + std::to_string(factor));
    if (w % factor || h % factor)
        throw Error(std::string(what) + " of " + std::to_string(w) + " x " + std::to_string(h) +
                    " pixels is not a whole number of " + std::to_string(factor) + " x " +
                    std::to_string(factor) + " blocks (resolution factor " + std::to_string(factor) + ")");
    if (w / factor < 2 || h / factor < 2)
        throw Error(std::string(what) + " of " + std::to_string(w) + " x " + std::to_string(h) +
                    " pixels at factor " + std::to_string(factor) + " gives fewer than 2 x 2 samples");
}

}  // namespace

std::vector<Polyline> label_contours(const std::int64_t* labels, int w, int h, int factor) {
    if (factor < 1) throw Error("label map: the resolution factor must be at least 1");
    return to_samples(contour_graph(LabelField{labels, w}, w, h), factor, factor > 1);
}

std::vector<Polyline> mask_contours(const double* alpha, int w, int h, int factor, double level) {
    if (!std::isfinite(level)) throw Error("mask level must be a finite number");
    if (factor < 1) throw Error("mask: the resolution factor must be at least 1");
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            if (!std::isfinite(alpha[std::size_t(j) * std::size_t(w) + std::size_t(i)]))
                throw Error("mask value at row " + std::to_string(j) + ", column " + std::to_string(i) + " is not a finite number");
    return to_samples(contour_graph(MaskField{alpha, w, level}, w, h), factor, false);
}

Rasterized codes_from_labels(const std::int64_t* labels, int w, int h, int factor, const RasterizeOptions& options) {
    check_map("label map", w, h, factor);
    return rasterize(label_contours(labels, w, h, factor), w / factor, h / factor, options);
}

Rasterized codes_from_mask(const double* alpha, int w, int h, int factor, double level,
                           const RasterizeOptions& options) {
    check_map("mask", w, h, factor);
    return rasterize(mask_contours(alpha, w, h, factor, level), w / factor, h / factor, options);
}

}  // namespace bixels
