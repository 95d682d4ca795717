// A read-only view of a grid of codes (spec section 2): all the boundary topology (cut
// sides, boundary points, the boundary graph and its counts) needs the codes alone, so the
// rasteriser can describe codes it has not yet paired with samples by the same rules as
// an Image.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bixels/code.hpp"

namespace bixels {

class CodeGrid {
public:
    // codes: row-major (height, width), alive while the view is used.
    CodeGrid(const std::uint8_t* codes, int width, int height) : codes_(codes), width_(width), height_(height) {}

    int width() const { return width_; }
    int height() const { return height_; }
    Code code(int x, int y) const { return Code(codes_[std::size_t(y) * width_ + x]); }

    // Is the sample edge (x,y)-(x+1,y) intact? Edges leaving the image count as intact,
    // so that a reader treats H of the last column as 1 (spec section 2).
    bool h_intact(int x, int y) const { return x + 1 >= width_ || code(x, y).h_intact(); }
    // Is the sample edge (x,y)-(x,y+1) intact? As above for V of the last row.
    bool v_intact(int x, int y) const { return y + 1 >= height_ || code(x, y).v_intact(); }

private:
    const std::uint8_t* codes_;
    int width_, height_;
};

}  // namespace bixels
