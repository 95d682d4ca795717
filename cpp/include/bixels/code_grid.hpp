// A grid of codes (spec sections 2 and 2a) with its point bits p: all the boundary topology
// (cut sides, boundary points, the boundary graph and its counts) needs the codes alone, so
// the rasteriser can describe codes it has not yet paired with samples by the same rules
// as an Image. Stored as numpy holds them: one byte per code for the paper's p = 3, two
// bytes otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bixels/code.hpp"

namespace bixels {

class CodeGrid {
public:
    CodeGrid() = default;
    // Every code without boundaries. Throws bixels::Error for p outside 3..7.
    CodeGrid(int width, int height, int point_bits = Code::kPaperPointBits);
    // Row-major (height, width) code bytes with p = 3.
    CodeGrid(int width, int height, std::vector<std::uint8_t> bytes);
    // Row-major (height, width) codes with p point bits (stored as bytes for p = 3);
    // throws bixels::Error naming the first sample with bits set above 2p+1.
    CodeGrid(int width, int height, int point_bits, std::vector<std::uint16_t> words);

    int width() const { return width_; }
    int height() const { return height_; }
    int point_bits() const { return point_bits_; }
    std::size_t size() const { return std::size_t(width_) * std::size_t(height_); }

    std::uint32_t value(std::size_t k) const { return narrow() ? bytes_[k] : words_[k]; }
    Code code(int x, int y) const { return Code(std::uint16_t(value(index(x, y))), point_bits_); }
    // The code keeps its sides and point; it must have this grid's point bits.
    void set_code(int x, int y, Code c);

    // Is the sample edge (x,y)-(x+1,y) intact? Edges leaving the image count as intact,
    // so that a reader treats H of the last column as 1 (spec section 2).
    bool h_intact(int x, int y) const { return x + 1 >= width_ || code(x, y).h_intact(); }
    // Is the sample edge (x,y)-(x,y+1) intact? As above for V of the last row.
    bool v_intact(int x, int y) const { return y + 1 >= height_ || code(x, y).v_intact(); }

    // The storage, for bindings: bytes when p = 3, 16-bit words otherwise.
    bool narrow() const { return point_bits_ == Code::kPaperPointBits; }
    void* data() { return narrow() ? static_cast<void*>(bytes_.data()) : words_.data(); }
    std::size_t bytes_per_code() const { return narrow() ? 1 : 2; }

    bool operator==(const CodeGrid& o) const {
        return width_ == o.width_ && height_ == o.height_ && point_bits_ == o.point_bits_ && bytes_ == o.bytes_ &&
               words_ == o.words_;
    }
    bool operator!=(const CodeGrid& o) const { return !(*this == o); }

    // Throws bixels::Error unless 3 <= p <= 7, naming `what` (an attribute, an argument).
    static void check_point_bits(int point_bits, const char* what);

private:
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width_) + std::size_t(x); }

    int width_ = 0, height_ = 0, point_bits_ = Code::kPaperPointBits;
    std::vector<std::uint8_t> bytes_;
    std::vector<std::uint16_t> words_;
};

}  // namespace bixels
