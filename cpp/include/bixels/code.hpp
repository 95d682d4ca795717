// The code byte every bixel sample carries (spec section 2).
//
//   bit 7 (0x80)  V: the sample edge (x,y)-(x,y+1) is intact (1) or cut (0)
//   bit 6 (0x40)  H: the sample edge (x,y)-(x+1,y) is intact (1) or cut (0)
//   bits 5..3     i: boundary point of tile (x,y) at xp = (i + 0.5) / 8
//   bits 2..0     j: boundary point of tile (x,y) at yp = (j + 0.5) / 8
#pragma once

#include <cstdint>

namespace bixels {

struct Code {
    static constexpr std::uint8_t kVIntact = 0x80;
    static constexpr std::uint8_t kHIntact = 0x40;
    static constexpr std::uint8_t kNoBoundary = kVIntact | kHIntact;  // 0xC0
    static constexpr int kPointBits = 3;
    static constexpr int kPointSteps = 1 << kPointBits;  // 8

    std::uint8_t bits = kNoBoundary;

    constexpr Code() = default;
    constexpr explicit Code(std::uint8_t b) : bits(b) {}

    static constexpr Code make(bool v_intact, bool h_intact, int i, int j) {
        return Code(static_cast<std::uint8_t>((v_intact ? kVIntact : 0) |
                                              (h_intact ? kHIntact : 0) |
                                              ((i & 7) << 3) | (j & 7)));
    }

    constexpr bool v_intact() const { return (bits & kVIntact) != 0; }
    constexpr bool h_intact() const { return (bits & kHIntact) != 0; }
    constexpr int i() const { return (bits >> 3) & 7; }
    constexpr int j() const { return bits & 7; }
    // Boundary point of the tile whose A corner holds this code, in tile-local units.
    constexpr double xp() const { return point_offset(i()); }
    constexpr double yp() const { return point_offset(j()); }

    // The half-cell offset keeps points off tile corners and sides.
    static constexpr double point_offset(int k) { return (k + 0.5) / kPointSteps; }
    // The nearest grid step for a tile-local coordinate in [0, 1].
    static constexpr int point_index(double local) {
        const int k = static_cast<int>(local * kPointSteps);
        return k < 0 ? 0 : (k > kPointSteps - 1 ? kPointSteps - 1 : k);
    }
};

}  // namespace bixels
