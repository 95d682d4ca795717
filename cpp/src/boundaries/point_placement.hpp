// Internal to rasterising: where each tile's boundary point goes (the rules are in
// bixels/rasterize.hpp), and the second pass that moves the free points.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/rasterize.hpp"
#include "boundaries/raster_pieces.hpp"

namespace bixels::raster {

// A tile with a cut side, its pieces (order[begin .. end)), and whether its point is free
// to move (not a junction, end or corner).
struct TilePieces {
    long long tile;
    std::size_t begin, end;
    bool free;
};

// The grid point (i, j) of tile (tx, ty) from the pieces piece_ids passing through it;
// returns whether it is free to move.
bool choose_point(int tx, int ty, int tiles_x, int tiles_y, const std::vector<std::size_t>& piece_ids,
                  const std::vector<Piece>& pieces, const std::vector<PiecePoint>& pts,
                  const RasterizeOptions& options, int& i, int& j);

// Moves free points by up to about 3/8 sample where that brings the stored segments around
// their tile closer to the input; writes the codes' point bits. tiles must be sorted by
// tile. The result does not depend on threads (0: all cores).
void refine_points(CodeGrid& codes, const std::vector<TilePieces>& tiles, const std::vector<std::size_t>& order,
                   const std::vector<Piece>& pieces, const std::vector<PiecePoint>& points, int sweeps,
                   int threads);

}  // namespace bixels::raster
