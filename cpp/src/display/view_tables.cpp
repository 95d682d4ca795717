#include "bixels/view_tables.hpp"

#include <algorithm>
#include <string>

#include "bixels/error.hpp"
#include "bixels/parallel.hpp"
#include "bixels/tile.hpp"
#include "display/residue.hpp"

namespace bixels {

namespace {

static_assert(ViewTables::kMaxRegions == kMaxResidueRegions, "a record holds every region with a residue");

// The region of slot `slot` of a tile with geometry g (see the header), found by
// region_at at a point inside it, so that the slots follow the one region rule.
bool slot_region(const TileGeometry& g, int slot, Region& out) {
    if (is_dangling_end(g.cut_count)) {
        if (slot > 1) return false;
        int side = 0;
        while (!(g.cut_sides & (1u << side))) ++side;
        // Towards the side's corner, just off the segment: between the crossing and the
        // corner on the side, halfway to the boundary point.
        const double corner = slot == 0 ? side : side + 1;
        double sx, sy;
        perimeter_point(0.5 * (g.crossing[side] + corner), sx, sy);
        out = region_at(g, 0.5 * (g.bpx + sx), 0.5 * (g.bpy + sy));
        return out.dangling;
    }
    double c[4];
    int n = 0;
    for (int side = 0; side < 4; ++side)
        if (g.cut_sides & (1u << side)) c[n++] = g.crossing[side];
    if (slot >= n) return false;
    const double hi = slot + 1 < n ? c[slot + 1] : c[0] + 4.0;
    double mid = 0.5 * (c[slot] + hi);
    if (mid >= 4.0) mid -= 4.0;
    double sx, sy;
    perimeter_point(mid, sx, sy);
    out = region_at(g, 0.5 * (g.bpx + sx), 0.5 * (g.bpy + sy));
    return true;
}

// scratch: img.channels() * 4 doubles, for residue_polynomial's every channel.
void fill_record(const Image& img, int tx, int ty, int channels, double* scratch, float* record) {
    const TileGeometry g = tile_geometry(img, tx, ty);
    record[0] = float(g.bpx);
    record[1] = float(g.bpy);
    record[2] = float(g.cut_sides);
    record[3] = float(g.cut_count);
    for (int s = 0; s < 4; ++s) record[4 + s] = float(g.cut_sides & (1u << s) ? g.crossing[s] : 0.0);
    float* slots = record + 4 * ViewTables::kHeaderTexels;
    for (int slot = 0; slot < ViewTables::kMaxRegions; ++slot) {
        float* out = slots + std::size_t(slot) * channels * 4;
        Region r;
        if (!slot_region(g, slot, r) || residue_free(r)) {
            std::fill(out, out + channels * 4, 0.0f);
            continue;
        }
        residue_polynomial(img, tx, ty, g, r, scratch);
        for (int i = 0; i < channels * 4; ++i) out[i] = float(scratch[i]);
    }
}

}  // namespace

void view_tables(ViewTables& out, const Image& img, int channels, int threads) {
    const int most = std::min(ViewTables::kMaxChannels, img.channels());
    if (channels < 1 || channels > most)
        throw Error("view tables: channels must lie in 1-" + std::to_string(most) + " for an image of " +
                    std::to_string(img.channels()) + " channels, got " + std::to_string(channels));
    out.channels = channels;
    out.tiles_x = std::max(img.width() - 1, 0);
    out.tiles_y = std::max(img.height() - 1, 0);
    out.tile_record.assign(std::size_t(out.tiles_x) * std::size_t(out.tiles_y), -1);
    std::vector<std::int32_t> tile_of_record;  // (ty * tiles_x + tx) of each record
    const CodeGrid& codes = img.codes();
    for (int ty = 0; ty < out.tiles_y; ++ty)
        for (int tx = 0; tx < out.tiles_x; ++tx)
            if (tile_has_cut(codes, tx, ty)) {
                const std::size_t t = std::size_t(ty) * out.tiles_x + tx;
                out.tile_record[t] = std::int32_t(tile_of_record.size());
                tile_of_record.push_back(std::int32_t(t));
            }
    const std::size_t stride = std::size_t(out.texels_per_record()) * 4;
    out.records.assign(tile_of_record.size() * stride, 0.0f);
    parallel_for(0, tile_of_record.size(), threads, 256, [&](std::size_t b, std::size_t e) {
        std::vector<double> scratch(std::size_t(img.channels()) * 4);
        for (std::size_t i = b; i < e; ++i) {
            const int t = tile_of_record[i];
            fill_record(img, t % out.tiles_x, t / out.tiles_x, channels, scratch.data(),
                        out.records.data() + i * stride);
        }
    });
}

ViewTables view_tables(const Image& img, int channels, int threads) {
    ViewTables out;
    view_tables(out, img, channels, threads);
    return out;
}

}  // namespace bixels
