// What a GPU needs to display a bixel image (spec sections 3-6), for the viewer
// (`bixels view`): the residue of every region of every boundary tile as polynomials, made
// here by the same patch code render() uses, so that the viewer's shader holds no patch
// formulas, only the choice of region and the area display.
//
// A boundary tile's record is texels_per_record() RGBA float texels:
//   0: (bpx, bpy, cut sides as bits, cut count), the boundary point tile-local;
//   1: the perimeter parameter where each side's segment crosses it (0 for uncut sides);
//   2 + slot * channels + c: the residue (with boundaries minus bilinear) of region `slot`,
//      channel c, as the coefficients of (1, dx, dy, dx dy).
// Region slots: with two or more cut sides, slot k is the sector that starts at the k-th
// crossing in walk order (A -> B -> C -> D; a point before the first crossing is in the
// last sector); for a dangling end, slot 0 is the near part holding the cut side's first
// corner and slot 1 the part holding its second (the far half has no residue). Unused
// slots are zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/image.hpp"

namespace bixels {

struct ViewTables {
    static constexpr int kHeaderTexels = 2;
    static constexpr int kMaxRegions = 4;   // sectors of a tile with four cut sides
    static constexpr int kMaxChannels = 4;  // one RGBA texture of samples

    int channels = 0;          // the image's leading channels the residues cover
    int tiles_x = 0, tiles_y = 0;
    // Per tile, row-major: the index of its record, or -1 for a tile with no cut side.
    std::vector<std::int32_t> tile_record;
    // record_count() records of texels_per_record() * 4 floats.
    std::vector<float> records;

    int texels_per_record() const { return kHeaderTexels + kMaxRegions * channels; }
    std::size_t record_count() const {
        return records.size() / (std::size_t(texels_per_record()) * 4);
    }
};

// Write-into form. channels: 1 to min(kMaxChannels, img.channels()); threads 0: all cores.
// Throws bixels::Error for a channel count out of range.
void view_tables(ViewTables& out, const Image& img, int channels, int threads = 0);
// Result-returning form.
ViewTables view_tables(const Image& img, int channels, int threads = 0);

}  // namespace bixels
