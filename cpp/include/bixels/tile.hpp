// Tile geometry (spec sections 3 and 4): which sides of a tile are cut, where its boundary
// point sits, where each segment crosses a side, and which region a point falls in.
//
// Tile (x, y) has corners A=(x,y), B=(x+1,y), C=(x+1,y+1), D=(x,y+1) and local coordinates
// dx, dy in [0, 1]. Its boundary is walked A -> B -> C -> D; a point of the boundary has the
// perimeter parameter AB: dx, BC: 1 + dy, CD: 2 + (1 - dx), DA: 3 + (1 - dy), so corner k
// (A=0, B=1, C=2, D=3) sits at parameter k and side k spans (k, k + 1).
#pragma once

#include "bixels/image.hpp"

namespace bixels {

enum Corner : int { kA = 0, kB = 1, kC = 2, kD = 3 };
enum Side : int { kAB = 0, kBC = 1, kCD = 2, kDA = 3 };

// Corner offsets from the tile origin.
constexpr int kCornerDX[4] = {0, 1, 1, 0};
constexpr int kCornerDY[4] = {0, 0, 1, 1};

constexpr unsigned kAllCorners = 0xF;

// The sides of tile (tx, ty) that are cut, bit s for side s: the one rule for "this tile
// holds a boundary point" (spec section 3), which the renderer, the rasteriser, the
// boundary graph and every report read.
inline unsigned tile_cut_sides(const CodeGrid& codes, int tx, int ty) {
    return unsigned(!codes.h_intact(tx, ty)) << kAB | unsigned(!codes.v_intact(tx + 1, ty)) << kBC |
           unsigned(!codes.h_intact(tx, ty + 1)) << kCD | unsigned(!codes.v_intact(tx, ty)) << kDA;
}
inline bool tile_has_cut(const CodeGrid& codes, int tx, int ty) { return tile_cut_sides(codes, tx, ty) != 0; }
inline int cut_side_count(unsigned cut_sides) {
    return int(cut_sides & 1u) + int(cut_sides >> 1 & 1u) + int(cut_sides >> 2 & 1u) + int(cut_sides >> 3 & 1u);
}
// A boundary point with three or four segments is a junction; with one, a dangling end
// (spec section 4).
constexpr bool is_junction(int cut_count) { return cut_count >= 3; }
constexpr bool is_dangling_end(int cut_count) { return cut_count == 1; }

struct TileGeometry {
    unsigned cut_sides = 0;     // bit s set when side s is cut
    int cut_count = 0;
    double bpx = 0.5, bpy = 0.5;  // boundary point, tile-local (meaningful when cut_sides != 0)
    double crossing[4] = {0, 0, 0, 0};  // perimeter parameter where side s's segment crosses it
};

// The image must have at least 2 x 2 samples and (tx, ty) must be a tile.
TileGeometry tile_geometry(const CodeGrid& codes, int tx, int ty);
inline TileGeometry tile_geometry(const Image& img, int tx, int ty) { return tile_geometry(img.codes(), tx, ty); }

// Tile-local position of a perimeter parameter.
void perimeter_point(double s, double& dx, double& dy);

// A tile region: the corners it holds, and for the near half of a dangling end
// (a tile with one cut side) which side and which of its corners.
struct Region {
    unsigned corners = kAllCorners;  // bit k set when corner k is in the region
    bool dangling = false;           // near half of a dangling end
    int side = -1;                   // the cut side, when dangling
    int corner = -1;                 // the cut side's corner this part holds, when dangling
};

// The region holding tile-local point (dx, dy).
Region region_at(const TileGeometry& g, double dx, double dy);

}  // namespace bixels
