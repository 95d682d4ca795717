#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "bixels/code.hpp"
#include "bixels/code_grid.hpp"
#include "bixels/error.hpp"
#include "bixels/image.hpp"
#include "boundary_oracle.hpp"  // gtest prints code grids value by value
#include "error_of.hpp"

using bixels::Code;
using bixels::CodeGrid;

namespace {

constexpr int kP3 = Code::kPaperPointBits;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(Code, DecodesFields) {
    const Code c(0x80 | (5 << 3) | 2, kP3);
    EXPECT_TRUE(c.v_intact());
    EXPECT_FALSE(c.h_intact());
    EXPECT_EQ(c.i(), 5);
    EXPECT_EQ(c.j(), 2);
    EXPECT_DOUBLE_EQ(c.xp(), 5.5 / 8);
    EXPECT_DOUBLE_EQ(c.yp(), 2.5 / 8);
}

TEST(Code, MakeRoundTripsEveryByte) {
    for (int b = 0; b < 256; ++b) {
        const Code c(static_cast<std::uint8_t>(b), kP3);
        EXPECT_EQ(Code::make(c.v_intact(), c.h_intact(), c.i(), c.j(), kP3).bits, b);
    }
}

TEST(Code, DefaultHasNoBoundary) {
    EXPECT_EQ(Code().bits, 0xC0);
    EXPECT_EQ(Code().point_bits, 3);
    EXPECT_TRUE(Code().v_intact() && Code().h_intact());
}

TEST(Code, PointIndexIsNearestGridStep) {
    for (int k = 0; k < 8; ++k) EXPECT_EQ(Code::point_index(Code::point_offset(k, kP3), kP3), k);
    EXPECT_EQ(Code::point_index(-0.2, kP3), 0);
    EXPECT_EQ(Code::point_index(1.0, kP3), 7);
}

// Spec section 2a: the constants of every p in 3..7, as the formula gives them.
TEST(Code, ConstantsFollowTheFormulaForEveryPointBitCount) {
    EXPECT_EQ(Code::kPaperPointBits, 3);
    EXPECT_EQ(Code::kMinPointBits, 3);
    EXPECT_EQ(Code::kMaxPointBits, 7);
    EXPECT_EQ(Code::v_bit(3), 0x80);
    EXPECT_EQ(Code::h_bit(3), 0x40);
    EXPECT_EQ(Code::no_boundary(3), 0xC0);
    EXPECT_EQ(Code::value_limit(3), 256u);
    EXPECT_EQ(Code::value_limit(7), 65536u);  // every p fits 16 bits
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        EXPECT_TRUE(Code::valid_point_bits(p));
        EXPECT_EQ(Code::steps(p), 1 << p);
        EXPECT_EQ(std::uint32_t(Code::v_bit(p)), std::uint32_t(1) << (2 * p + 1));
        EXPECT_EQ(std::uint32_t(Code::h_bit(p)), std::uint32_t(1) << (2 * p));
        EXPECT_EQ(std::uint32_t(Code::no_boundary(p)), 3u << (2 * p));
        EXPECT_EQ(Code::value_limit(p), std::uint32_t(1) << (2 * p + 2));
        const Code none(Code::no_boundary(p), p);
        EXPECT_TRUE(none.v_intact() && none.h_intact());
        EXPECT_EQ(none.i(), 0);
        EXPECT_EQ(none.j(), 0);
    }
    for (int p : {-1, 0, 1, 2, 8, 9, 16}) EXPECT_FALSE(Code::valid_point_bits(p)) << p;
}

// Every value below value_limit(p) decodes to the spec's fields, and make() gives it back.
TEST(Code, MakeAndDecodeRoundTripEveryValueOfEveryPointBitCount) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const std::uint32_t n = std::uint32_t(1) << p;  // 2^p
        int failures = 0;
        for (std::uint32_t value = 0; value < Code::value_limit(p) && failures < 10; ++value) {
            const Code c(std::uint16_t(value), p);
            // The formula, read by division: code = V 2^(2p+1) + H 2^(2p) + i 2^p + j.
            const bool v = value / (n * n * 2) == 1, h = value / (n * n) % 2 == 1;
            const int i = int(value / n % n), j = int(value % n);
            const bool ok = c.point_bits == p && c.steps() == int(n) && c.v_intact() == v && c.h_intact() == h &&
                            c.i() == i && c.j() == j && c.xp() == (i + 0.5) / n && c.yp() == (j + 0.5) / n &&
                            Code::make(v, h, i, j, p).bits == value && Code::make(v, h, i, j, p).point_bits == p &&
                            c.with_point(i, j).bits == value && c.with_sides(v, h).bits == value;
            EXPECT_TRUE(ok) << "value " << value;
            failures += !ok;
        }
    }
}

// With p = 3 the code is the paper's byte: V = 0x80, H = 0x40, i << 3 | j.
TEST(Code, PaperPointBitsGiveThePaperByte) {
    for (int v = 0; v < 2; ++v)
        for (int h = 0; h < 2; ++h)
            for (int i = 0; i < 8; ++i)
                for (int j = 0; j < 8; ++j)
                    EXPECT_EQ(Code::make(v, h, i, j, kP3).bits, (v ? 0x80 : 0) | (h ? 0x40 : 0) | i << 3 | j)
                        << v << h << " " << i << ", " << j;
}

// with_point and with_sides change only what they name, on every grid.
TEST(Code, WithPointAndWithSidesKeepTheRest) {
    std::mt19937 rng(41);
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        std::uniform_int_distribution<std::uint32_t> value(0, Code::value_limit(p) - 1);
        std::uniform_int_distribution<int> step(0, Code::steps(p) - 1);
        for (int round = 0; round < 200; ++round) {
            const Code c(std::uint16_t(value(rng)), p);
            const int i = step(rng), j = step(rng);
            const Code moved = c.with_point(i, j);
            EXPECT_EQ(moved.point_bits, p);
            EXPECT_EQ(moved.v_intact(), c.v_intact());
            EXPECT_EQ(moved.h_intact(), c.h_intact());
            EXPECT_EQ(moved.i(), i);
            EXPECT_EQ(moved.j(), j);
            const bool v = round % 2, h = round / 2 % 2;
            const Code cut = c.with_sides(v, h);
            EXPECT_EQ(cut.point_bits, p);
            EXPECT_EQ(cut.v_intact(), v);
            EXPECT_EQ(cut.h_intact(), h);
            EXPECT_EQ(cut.i(), c.i());
            EXPECT_EQ(cut.j(), c.j());
        }
    }
}

TEST(Code, PointIndexIsNearestGridStepForEveryPointBitCount) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> local(0.0, 1.0);
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const int n = 1 << p;
        for (int k = 0; k < n; ++k) {
            EXPECT_DOUBLE_EQ(Code::point_offset(k, p), (k + 0.5) / n);
            EXPECT_EQ(Code::point_index(Code::point_offset(k, p), p), k);
        }
        EXPECT_EQ(Code::point_index(-0.2, p), 0);
        EXPECT_EQ(Code::point_index(0.0, p), 0);
        EXPECT_EQ(Code::point_index(1.0, p), n - 1);
        EXPECT_EQ(Code::point_index(1.7, p), n - 1);
        // Any coordinate in [0, 1] lies within half a step of its grid point.
        for (int round = 0; round < 1000; ++round) {
            const double l = local(rng);
            const int k = Code::point_index(l, p);
            ASSERT_GE(k, 0);
            ASSERT_LT(k, n);
            EXPECT_LE(std::abs(Code::point_offset(k, p) - l), 0.5 / n + 1e-15) << l;
        }
    }
}

TEST(CodeGrid, NewGridsHoldNoBoundaryInTheirStorage) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const CodeGrid g(5, 3, p);
        EXPECT_EQ(g.width(), 5);
        EXPECT_EQ(g.height(), 3);
        EXPECT_EQ(g.point_bits(), p);
        EXPECT_EQ(g.size(), 15u);
        for (std::size_t k = 0; k < g.size(); ++k) EXPECT_EQ(g.value(k), 3u << (2 * p)) << k;
        EXPECT_EQ(g.code(4, 2).point_bits, p);
        // One byte per code for the paper's p = 3, 16-bit words otherwise.
        EXPECT_EQ(g.narrow(), p == 3);
        EXPECT_EQ(g.bytes_per_code(), p == 3 ? 1u : 2u);
    }
    EXPECT_EQ(CodeGrid(4, 4).point_bits(), 3);
}

TEST(CodeGrid, SetCodeStoresTheValueAndItsFields) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        CodeGrid g(4, 3, p);
        const int n = 1 << p;
        const Code c = Code::make(false, true, n - 1, n / 2 + 1, p);
        g.set_code(2, 1, c);
        EXPECT_EQ(g.value(std::size_t(1) * 4 + 2), std::uint32_t(1) << (2 * p) | std::uint32_t(n - 1) << p |
                                                        std::uint32_t(n / 2 + 1));
        EXPECT_EQ(g.code(2, 1).bits, c.bits);
        EXPECT_FALSE(g.v_intact(2, 1));
        EXPECT_TRUE(g.h_intact(2, 1));
        EXPECT_EQ(g.value(0), std::uint32_t(Code::no_boundary(p)));  // the others stay
        EXPECT_NE(g, CodeGrid(4, 3, p));
        // Edges leaving the image count as intact whatever the code says.
        g.set_code(3, 2, Code::make(false, false, 0, 0, p));
        EXPECT_TRUE(g.v_intact(3, 2));
        EXPECT_TRUE(g.h_intact(3, 2));
    }
}

TEST(CodeGrid, EqualityComparesSizePointBitsAndValues) {
    EXPECT_EQ(CodeGrid(4, 3, 5), CodeGrid(4, 3, 5));
    EXPECT_NE(CodeGrid(4, 3, 5), CodeGrid(4, 3, 6));
    EXPECT_NE(CodeGrid(4, 3, 5), CodeGrid(3, 4, 5));
    EXPECT_EQ(CodeGrid(2, 2, std::vector<std::uint8_t>(4, 0xC0)), CodeGrid(2, 2));
    EXPECT_EQ(CodeGrid(2, 2, 3, std::vector<std::uint16_t>(4, 0xC0)), CodeGrid(2, 2));
    EXPECT_EQ(CodeGrid(2, 2, 6, std::vector<std::uint16_t>(4, Code::no_boundary(6))), CodeGrid(2, 2, 6));
}

TEST(CodeGrid, BadPointBitsAreRefused) {
    for (int p : {-1, 0, 2, 8, 16}) {
        SCOPED_TRACE("p = " + std::to_string(p));
        EXPECT_THROW(CodeGrid(4, 3, p), bixels::Error);
        EXPECT_THROW(CodeGrid(4, 3, p, std::vector<std::uint16_t>(12, 0)), bixels::Error);
        EXPECT_THROW(bixels::Image(4, 3, 1, p), bixels::Error);
        const std::string m = error_of([&] { CodeGrid(4, 3, p); });
        EXPECT_TRUE(has(m, std::to_string(p)) && has(m, "3") && has(m, "7")) << m;
    }
}

// A value with bits set above bit 2p+1 is no code of p point bits: refused, naming the sample.
TEST(CodeGrid, ValuesAboveTheLimitAreRefusedNamingTheSample) {
    for (int p = Code::kMinPointBits; p < Code::kMaxPointBits; ++p) {  // at p = 7 every uint16 is a code
        SCOPED_TRACE("p = " + std::to_string(p));
        const int w = 5, h = 4;
        std::vector<std::uint16_t> words(std::size_t(w) * h, Code::no_boundary(p));
        words[std::size_t(2) * w + 3] = std::uint16_t(Code::value_limit(p) - 1);  // the largest code: fine
        EXPECT_EQ(CodeGrid(w, h, p, words).value(std::size_t(2) * w + 3), Code::value_limit(p) - 1);
        words[std::size_t(2) * w + 3] = std::uint16_t(Code::value_limit(p));
        const std::string m = error_of([&] { CodeGrid(w, h, p, words); });
        EXPECT_TRUE(has(m, "column 3, row 2")) << m;
        EXPECT_TRUE(has(m, std::to_string(Code::value_limit(p)))) << m;
        words[std::size_t(2) * w + 3] = 0xFFFF;
        EXPECT_TRUE(has(error_of([&] { CodeGrid(w, h, p, words); }), "column 3, row 2"));
    }
    const std::vector<std::uint16_t> all(std::size_t(6), 0xFFFF);
    EXPECT_EQ(CodeGrid(3, 2, 7, all).value(5), 0xFFFFu);
}

TEST(CodeGrid, CountsThatDoNotMatchTheSizeAreRefused) {
    EXPECT_THROW(CodeGrid(4, 3, std::vector<std::uint8_t>(11)), bixels::Error);
    EXPECT_THROW(CodeGrid(4, 3, 5, std::vector<std::uint16_t>(13)), bixels::Error);
    EXPECT_THROW(CodeGrid(-1, 3, 5), bixels::Error);
    // An image takes only codes of its own size.
    EXPECT_THROW(bixels::Image(4, 3, 1, std::vector<float>(12), CodeGrid(3, 4, 5)), bixels::Error);
    const bixels::Image img(4, 3, 1, std::vector<float>(12), CodeGrid(4, 3, 5));
    EXPECT_EQ(img.point_bits(), 5);
    EXPECT_EQ(img.codes(), CodeGrid(4, 3, 5));
}

TEST(CodeGrid, SetCodeRefusesCodesOfOtherPointBits) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        CodeGrid g(3, 3, p);
        for (int q = Code::kMinPointBits; q <= Code::kMaxPointBits; ++q) {
            SCOPED_TRACE("grid p = " + std::to_string(p) + ", code p = " + std::to_string(q));
            if (q == p) {
                EXPECT_NO_THROW(g.set_code(1, 1, Code(Code::no_boundary(q), q)));
            } else {
                EXPECT_THROW(g.set_code(1, 1, Code(Code::no_boundary(q), q)), bixels::Error);
                EXPECT_EQ(g, CodeGrid(3, 3, p));  // unchanged
            }
        }
        bixels::Image img(3, 3, 1, p);
        EXPECT_EQ(img.point_bits(), p);
        if (p != 3) EXPECT_THROW(img.set_code(0, 0, Code()), bixels::Error);
    }
}

// A code with bits above 2p+1 is no code of p point bits: set_code refuses it as the
// constructor does, in both storage kinds.
TEST(CodeGrid, SetCodeNeverStoresBitsAboveTheCode) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        CodeGrid g(2, 2, p);
        if (Code::value_limit(p) > 0xFFFF) continue;  // p = 7: every 16-bit value is a code
        EXPECT_THROW(g.set_code(0, 0, Code(std::uint16_t(Code::value_limit(p)), p)), bixels::Error);
        EXPECT_EQ(g, CodeGrid(2, 2, p));
    }
}
