#include "bixels/resample.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <string>

#include "bixels/boundary_graph.hpp"
#include "bixels/boundary_stats.hpp"
#include "bixels/output_size.hpp"
#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"
#include "bixels/parallel.hpp"
#include "resample/map_inversion.hpp"
#include "resample/source_regions.hpp"

namespace bixels {

using resample::NumericInverse;
using resample::SourceRegions;

namespace {

// Supersamples per footprint axis at most: maps shrinking by more than this over
// footprint_density average a sparser grid.
constexpr int kMaxFootprintSamples = 64;
// Densifying a non-affine map: rounds of subdivision, and pieces per segment per round.
constexpr int kDensifyRounds = 6;
constexpr double kMaxPiecesPerSegment = 4096;
// Boundary points densifying may make at most (memory, and the rasteriser's time), and how
// far beyond the destination (in its samples) segments still count as inside it.
constexpr std::size_t kMaxDensifyPoints = 8'000'000;
constexpr double kDensifyMargin = 2.0;
// Largest destination, in samples.
constexpr double kMaxSamples = double(1u << 31);

void check_arguments(const Image& src, int width, int height, const ResampleOptions& opt) {
    if (src.width() < 2 || src.height() < 2)
        throw Error("resampling needs a source of at least 2 x 2 samples, got " + std::to_string(src.width()) +
                    " x " + std::to_string(src.height()));
    if (width < 2 || height < 2)
        throw Error("resampling needs an output of at least 2 x 2 samples, got " + std::to_string(width) + " x " +
                    std::to_string(height));
    if (double(width) * double(height) > kMaxSamples)
        throw Error("resampling output of " + std::to_string(width) + " x " + std::to_string(height) +
                    " samples is too large (limit 2^31 samples)");
    if (opt.footprint_density < 1 || opt.footprint_density > kMaxFootprintSamples)
        throw Error("resampling footprint_density must be 1 to 64, got " + std::to_string(opt.footprint_density));
    if (!(opt.densify_step > 0) || !std::isfinite(opt.densify_step))
        throw Error("resampling densify_step must be positive and finite, got " + std::to_string(opt.densify_step));
    if (opt.threads < 0) throw Error("threads must be 0 (all cores) or positive, got " + std::to_string(opt.threads));
    if (opt.point_bits) CodeGrid::check_point_bits(opt.point_bits, "point_bits");
}

// inverse(X) for every destination sample X, row-major (x, y) pairs.
std::vector<double> source_positions(const CoordinateMap& inverse, int width, int height, int threads) {
    std::vector<double> xy(std::size_t(width) * std::size_t(height) * 2);
    auto rows = [&](std::size_t y0, std::size_t y1) {
        double* p = xy.data() + y0 * std::size_t(width) * 2;
        for (std::size_t y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x, p += 2) p[0] = x, p[1] = double(y);
        inverse.apply(xy.data() + y0 * std::size_t(width) * 2, (y1 - y0) * std::size_t(width));
    };
    if (inverse.thread_safe()) parallel_for(0, std::size_t(height), threads, 16, rows);
    else rows(0, std::size_t(height));  // one large batch from this thread
    return xy;
}

// The destination samples; own_region[k] is the source region sample k shows.
void resample_samples(const Image& src, const SourceRegions& regions, const std::vector<double>& pos, int width,
                      int height, const ResampleOptions& opt, std::vector<float>& samples,
                      std::vector<int>& own_region, ResizeReport& report) {
    const int C = src.channels();
    samples.assign(std::size_t(width) * std::size_t(height) * std::size_t(C), 0.0f);
    own_region.assign(std::size_t(width) * std::size_t(height), -1);
    std::atomic<long long> averaged{0}, limited{0};
    auto at = [&](int x, int y) { return pos.data() + 2 * (std::size_t(y) * width + x); };
    // Footprint axis: supersample count, and the source step per destination sample
    // (zero where the map does not shrink along it: point evaluation there).
    auto axis = [&](const double* lo, const double* hi, double span, double& ux, double& uy) {
        ux = (hi[0] - lo[0]) / span;
        uy = (hi[1] - lo[1]) / span;
        const double length = std::sqrt(ux * ux + uy * uy);
        if (!(length > 1.0 + 1e-9)) {  // not shrinking (a rotation, up to rounding)
            ux = uy = 0;
            return 1;
        }
        return int(std::min<double>(kMaxFootprintSamples, std::ceil(opt.footprint_density * length)));
    };
    parallel_for(0, std::size_t(height), opt.threads, 4, [&](std::size_t y0, std::size_t y1) {
        std::vector<double> sum(static_cast<std::size_t>(C));
        std::vector<float> value(static_cast<std::size_t>(C));
        long long my_averaged = 0, my_limited = 0;
        for (int y = int(y0); y < int(y1); ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t k = std::size_t(y) * width + x;
                const double* p = at(x, y);
                float* out = samples.data() + k * C;
                const int own = own_region[k] = regions.at(src, p[0], p[1]);
                // The local Jacobian of the inverse map from the neighbouring positions.
                const int xl = std::max(x - 1, 0), xr = std::min(x + 1, width - 1);
                const int yl = std::max(y - 1, 0), yr = std::min(y + 1, height - 1);
                double ux, uy, vx, vy;
                const int nu = axis(at(xl, y), at(xr, y), xr - xl, ux, uy);
                const int nv = axis(at(x, yl), at(x, yr), yr - yl, vx, vy);
                if ((nu == 1 && nv == 1) || own < 0) {
                    evaluate(src, p[0], p[1], out);
                    continue;
                }
                ++my_averaged;
                std::fill(sum.begin(), sum.end(), 0.0);
                int kept = 0, total = 0;
                for (int b = 0; b < nv; ++b) {
                    const double fv = (b + 0.5) / nv - 0.5;
                    for (int a = 0; a < nu; ++a) {
                        const double fu = (a + 0.5) / nu - 0.5;
                        const double sx = p[0] + fu * ux + fv * vx, sy = p[1] + fu * uy + fv * vy;
                        ++total;
                        if (regions.at(src, sx, sy) != own) continue;
                        evaluate(src, sx, sy, value.data());
                        for (int c = 0; c < C; ++c) sum[std::size_t(c)] += value[std::size_t(c)];
                        ++kept;
                    }
                }
                if (kept < total) ++my_limited;
                if (kept == 0) evaluate(src, p[0], p[1], out);  // a sliver of region between supersamples
                else
                    for (int c = 0; c < C; ++c) out[c] = float(sum[std::size_t(c)] / kept);
            }
        averaged += my_averaged;
        limited += my_limited;
    });
    report.averaged_samples = averaged;
    report.region_limited_samples = limited;
}

// The two samples a boundary graph edge separates. Edges run from a tile's point to the
// point of the tile right of or below it, or to an exit beyond the tile grid's edge.
void separated_samples(const Point& a, const Point& b, int& x0, int& y0, int& x1, int& y1) {
    const int tx = int(std::floor(a.x)), ty = int(std::floor(a.y));
    if (b.x > tx + 1) x0 = x1 = tx + 1, y0 = ty, y1 = ty + 1;       // side BC
    else if (b.x < tx) x0 = x1 = tx, y0 = ty, y1 = ty + 1;          // side DA
    else if (b.y > ty + 1) x0 = tx, x1 = tx + 1, y0 = y1 = ty + 1;  // side CD
    else x0 = tx, x1 = tx + 1, y0 = y1 = ty;                        // side AB
}

// The source boundary graph without the boundaries of vanished islands: regions holding
// no destination sample whose every boundary edge separates them from one other region.
// Merging an island into its neighbour can make that neighbour an island in turn (nested
// rings), so this repeats until nothing changes.
PointGraph kept_boundary_graph(const Image& src, const SourceRegions& regions, const std::vector<int>& own_region,
                               ResizeReport& report) {
    PointGraph g = boundary_graph(src);
    const int R = regions.count();
    std::vector<long long> shown(static_cast<std::size_t>(R), 0);
    for (int r : own_region)
        if (r >= 0) ++shown[std::size_t(r)];
    for (long long s : shown) report.vanished_regions += s == 0;

    std::vector<std::pair<int, int>> sides(g.edges.size());  // the regions each edge separates
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
        const auto [a, b] = g.edges[e];
        int x0, y0, x1, y1;
        separated_samples(g.nodes[std::size_t(a)], g.nodes[std::size_t(b)], x0, y0, x1, y1);
        sides[e] = {regions.of_sample(x0, y0), regions.of_sample(x1, y1)};
    }
    const BoundaryStats source = boundary_stats(g, src.codes());
    report.source_points = source.points;
    report.source_junctions = source.junctions;

    std::vector<int> merged_into(static_cast<std::size_t>(R));
    for (int r = 0; r < R; ++r) merged_into[std::size_t(r)] = r;
    auto root = [&](int r) {
        while (merged_into[std::size_t(r)] != r) r = merged_into[std::size_t(r)];
        return r;
    };
    std::vector<char> dropped(g.edges.size(), 0);
    std::vector<std::pair<int, int>> pairs;
    for (bool changed = true; changed;) {
        changed = false;
        pairs.clear();
        for (std::size_t e = 0; e < g.edges.size(); ++e) {
            const int ra = root(sides[e].first), rb = root(sides[e].second);
            if (dropped[e] || ra == rb) continue;
            pairs.emplace_back(ra, rb);
            pairs.emplace_back(rb, ra);
        }
        std::sort(pairs.begin(), pairs.end());
        pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
        for (std::size_t k = 0; k < pairs.size();) {
            const int island = pairs[k].first;
            std::size_t end = k;
            while (end < pairs.size() && pairs[end].first == island) ++end;
            const int neighbour = pairs[k].second;
            const bool lone = end - k == 1;
            k = end;
            if (!lone || shown[std::size_t(island)] || root(neighbour) == root(island)) continue;
            merged_into[std::size_t(island)] = root(neighbour);
            ++report.dropped_regions;
            changed = true;
        }
        for (std::size_t e = 0; e < g.edges.size(); ++e)
            if (!dropped[e] && root(sides[e].first) == root(sides[e].second) && sides[e].first != sides[e].second) {
                dropped[e] = 1;
                ++report.dropped_segments;
            }
    }
    std::size_t keep = 0;
    for (std::size_t e = 0; e < g.edges.size(); ++e)
        if (!dropped[e]) g.edges[keep++] = g.edges[e];
    g.edges.resize(keep);
    return g;
}

// Subdivides, in the source, every segment whose image under `forward` is longer than
// `step`, mapping the new points, until none is (or the rounds run out). Segments mapped
// wholly beyond one side of the width x height destination are left as they are.
void densify(std::vector<Polyline>& source, std::vector<Polyline>& mapped, const CoordinateMap& forward,
             double step, int width, int height) {
    auto beyond = [&](Point a, Point b) {
        const double m = kDensifyMargin;
        return (a.x < -m && b.x < -m) || (a.y < -m && b.y < -m) || (a.x > width - 1 + m && b.x > width - 1 + m) ||
               (a.y > height - 1 + m && b.y > height - 1 + m);
    };
    for (int round = 0; round < kDensifyRounds; ++round) {
        std::vector<double> batch;
        std::vector<std::size_t> pieces;  // per segment of every polyline, in order
        std::size_t points = 0;
        for (const Polyline& line : source) points += line.size();
        for (std::size_t l = 0; l < source.size(); ++l)
            for (std::size_t s = 0; s + 1 < source[l].size(); ++s) {
                const Point a = mapped[l][s], b = mapped[l][s + 1];
                const double length = std::hypot(b.x - a.x, b.y - a.y);
                const std::size_t n = std::isfinite(length) && length > step && !beyond(a, b)
                                          ? std::size_t(std::min(std::ceil(length / step), kMaxPiecesPerSegment))
                                          : 1;
                if (points + batch.size() / 2 + n > kMaxDensifyPoints)
                    throw Error("warp: the map stretches the boundaries too far to follow them (more than " +
                                std::to_string(kMaxDensifyPoints) + " boundary points)");
                pieces.push_back(n);
                for (std::size_t k = 1; k < n; ++k) {
                    const double t = double(k) / double(n);
                    batch.push_back(source[l][s].x + t * (source[l][s + 1].x - source[l][s].x));
                    batch.push_back(source[l][s].y + t * (source[l][s + 1].y - source[l][s].y));
                }
            }
        if (batch.empty()) return;
        std::vector<double> images = batch;
        forward.apply(images.data(), images.size() / 2);
        std::size_t seg = 0, next = 0;
        for (std::size_t l = 0; l < source.size(); ++l) {
            Polyline src_line, dst_line;
            for (std::size_t s = 0; s < source[l].size(); ++s) {
                src_line.push_back(source[l][s]);
                dst_line.push_back(mapped[l][s]);
                if (s + 1 == source[l].size()) break;
                for (std::size_t k = 1; k < pieces[seg]; ++k, ++next) {
                    src_line.push_back({batch[2 * next], batch[2 * next + 1]});
                    dst_line.push_back({images[2 * next], images[2 * next + 1]});
                }
                ++seg;
            }
            source[l] = std::move(src_line);
            mapped[l] = std::move(dst_line);
        }
    }
}

// Splits polylines where points could not be mapped; returns how many were left out.
long long split_unmapped(std::vector<Polyline>& lines) {
    long long unmapped = 0;
    std::vector<Polyline> out;
    for (const Polyline& line : lines) {
        Polyline run;
        for (const Point& p : line) {
            if (std::isfinite(p.x) && std::isfinite(p.y)) {
                run.push_back(p);
                continue;
            }
            ++unmapped;
            if (run.size() >= 2) out.push_back(std::move(run));
            run.clear();
        }
        if (run.size() >= 2) out.push_back(std::move(run));
    }
    lines = std::move(out);
    return unmapped;
}

// Source points sharing a destination tile with another: where the new grid merges them.
long long merged_points(const PointGraph& mapped, const std::vector<Point>& source_nodes, const Image& src,
                        int width, int height) {
    std::vector<char> used(mapped.nodes.size(), 0);
    for (const auto& e : mapped.edges) used[std::size_t(e.first)] = used[std::size_t(e.second)] = 1;
    std::vector<long long> tiles;
    for (std::size_t v = 0; v < mapped.nodes.size(); ++v) {
        const Point s = source_nodes[v], p = mapped.nodes[v];
        if (!used[v] || s.x < 0 || s.y < 0 || s.x > src.width() - 1 || s.y > src.height() - 1) continue;
        if (!(p.x >= 0 && p.y >= 0 && p.x < width - 1 && p.y < height - 1)) continue;
        tiles.push_back((long long)(std::floor(p.y)) * (width - 1) + (long long)(std::floor(p.x)));
    }
    std::sort(tiles.begin(), tiles.end());
    return (long long)(tiles.size()) - (long long)(std::unique(tiles.begin(), tiles.end()) - tiles.begin());
}

// The new codes: the kept source boundaries mapped and rasterised on the new grid.
Rasterized resample_boundaries(const Image& src, PointGraph graph, const CoordinateMap& forward, bool affine,
                               int width, int height, const ResampleOptions& opt, ResizeReport& report) {
    const std::vector<Point> source_nodes = graph.nodes;
    std::vector<double> xy;
    xy.reserve(graph.nodes.size() * 2);
    for (const Point& p : graph.nodes) xy.push_back(p.x), xy.push_back(p.y);
    forward.apply(xy.data(), graph.nodes.size());
    for (std::size_t v = 0; v < graph.nodes.size(); ++v) graph.nodes[v] = {xy[2 * v], xy[2 * v + 1]};
    report.merged_points = merged_points(graph, source_nodes, src, width, height);
    // chain_polylines depends on the graph's topology only, so the chains line up.
    std::vector<Polyline> mapped = chain_polylines(graph);
    if (!affine) {
        std::vector<Polyline> source_lines = chain_polylines(PointGraph{source_nodes, graph.edges});
        densify(source_lines, mapped, forward, opt.densify_step, width, height);
    }
    report.unmapped_points = split_unmapped(mapped);
    RasterizeOptions raster = opt.raster;
    raster.threads = opt.threads;  // one thread count for the whole resample
    raster.point_bits = opt.point_bits ? opt.point_bits : src.point_bits();
    Rasterized r = rasterize(mapped, width, height, raster);
    report.raster = r.report;
    return r;
}

// Both forms of warp_bixels.
Image resample_image(const Image& src, const CoordinateMap& inverse, const CoordinateMap* forward, int width, int height,
               const ResampleOptions& options, ResizeReport* report) {
    check_arguments(src, width, height, options);
    // Its peak: the source positions, the new samples twice (solved, then the image), regions, codes.
    check_fits_in_memory(double(width) * double(height) * (22.0 + 8.0 * src.channels()),
                         "bixel image " + std::to_string(width) + " x " + std::to_string(height) + " x " +
                             std::to_string(src.channels()));
    ResizeReport local;
    ResizeReport& rep = report ? *report : local;
    rep = ResizeReport{};

    const std::vector<double> positions = source_positions(inverse, width, height, options.threads);
    const SourceRegions regions(src);
    std::vector<float> samples;
    std::vector<int> own_region;
    resample_samples(src, regions, positions, width, height, options, samples, own_region, rep);

    // The forward map: as given; else exact for an affine inverse; else numerical.
    std::unique_ptr<CoordinateMap> recovered;
    if (!forward) {
        if (const auto* affine_inverse = dynamic_cast<const AffineMap*>(&inverse))
            recovered = std::make_unique<AffineMap>(affine_inverse->inverse());
        else
            recovered = std::make_unique<NumericInverse>(inverse, positions, width, height);
        forward = recovered.get();
    }
    const bool affine = dynamic_cast<const AffineMap*>(forward) != nullptr;
    Rasterized codes = resample_boundaries(src, kept_boundary_graph(src, regions, own_region, rep), *forward,
                                           affine, width, height, options, rep);
    if (const auto* numeric = dynamic_cast<const NumericInverse*>(forward))
        rep.max_inverse_residual = numeric->max_residual();

    Image out(width, height, src.channels(), std::move(samples), std::move(codes.codes));
    out.set_channel_names(src.channel_names());
    out.set_model(src.model());
    return out;
}

}  // namespace

void warp_bixels(Image& dst, const Image& src, const CoordinateMap& inverse, const CoordinateMap* forward,
                 const ResampleOptions& options, ResizeReport* report) {
    dst = resample_image(src, inverse, forward, dst.width(), dst.height(), options, report);
}

Image warp_bixels(const Image& src, const CoordinateMap& inverse, const CoordinateMap* forward, int width,
                  int height, const ResampleOptions& options, ResizeReport* report) {
    return resample_image(src, inverse, forward, width, height, options, report);
}

}  // namespace bixels
