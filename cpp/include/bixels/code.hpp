// The code every bixel sample carries (spec sections 2 and 2a). With p point bits per axis,
//
//   code = V * 2^(2p+1) + H * 2^(2p) + i * 2^p + j,    0 <= i, j < 2^p
//
//   V  the sample edge (x,y)-(x,y+1) is intact (1) or cut (0)
//   H  the sample edge (x,y)-(x+1,y) is intact (1) or cut (0)
//   i  boundary point of tile (x,y) at xp = (i + 0.5) / 2^p
//   j  boundary point of tile (x,y) at yp = (j + 0.5) / 2^p
//
// p = 3 is the paper's byte (V = 0x80, H = 0x40); every p up to 7 fits 16 bits.
#pragma once

#include <cstdint>

namespace bixels {

struct Code {
    // The paper's byte, and the range spec section 2a allows.
    static constexpr int kPaperPointBits = 3;
    static constexpr int kMinPointBits = 3;
    static constexpr int kMaxPointBits = 7;

    std::uint16_t bits = no_boundary(kPaperPointBits);
    std::uint8_t point_bits = kPaperPointBits;

    constexpr Code() = default;
    constexpr Code(std::uint16_t value, int p) : bits(value), point_bits(std::uint8_t(p)) {}

    static constexpr bool valid_point_bits(int p) { return p >= kMinPointBits && p <= kMaxPointBits; }
    static constexpr int steps(int p) { return 1 << p; }
    static constexpr std::uint16_t v_bit(int p) { return std::uint16_t(1u << (2 * p + 1)); }
    static constexpr std::uint16_t h_bit(int p) { return std::uint16_t(1u << (2 * p)); }
    static constexpr std::uint16_t no_boundary(int p) { return std::uint16_t(v_bit(p) | h_bit(p)); }
    // Every code value with p point bits is below this.
    static constexpr std::uint32_t value_limit(int p) { return 1u << (2 * p + 2); }

    static constexpr Code make(bool v_intact, bool h_intact, int i, int j, int p) {
        const int mask = steps(p) - 1;
        return Code(std::uint16_t((v_intact ? v_bit(p) : 0u) | (h_intact ? h_bit(p) : 0u) |
                                  unsigned(i & mask) << p | unsigned(j & mask)),
                    p);
    }

    constexpr int steps() const { return steps(point_bits); }
    constexpr bool v_intact() const { return (bits & v_bit(point_bits)) != 0; }
    constexpr bool h_intact() const { return (bits & h_bit(point_bits)) != 0; }
    constexpr int i() const { return (bits >> point_bits) & (steps() - 1); }
    constexpr int j() const { return bits & (steps() - 1); }
    // Boundary point of the tile whose A corner holds this code, in tile-local units.
    constexpr double xp() const { return point_offset(i(), point_bits); }
    constexpr double yp() const { return point_offset(j(), point_bits); }

    // The same sides with another point, or the same point with other sides.
    constexpr Code with_point(int new_i, int new_j) const {
        return make(v_intact(), h_intact(), new_i, new_j, point_bits);
    }
    constexpr Code with_sides(bool v, bool h) const { return make(v, h, i(), j(), point_bits); }

    // The half-cell offset keeps points off tile corners and sides.
    static constexpr double point_offset(int k, int p) { return (k + 0.5) / steps(p); }
    // The grid step holding a tile-local coordinate in [0, 1] (the nearest point offset).
    static constexpr int point_index(double local, int p) {
        const int k = static_cast<int>(local * steps(p));
        return k < 0 ? 0 : (k > steps(p) - 1 ? steps(p) - 1 : k);
    }
};

}  // namespace bixels
