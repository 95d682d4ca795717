#include <gtest/gtest.h>

#include "bixels/code.hpp"

using bixels::Code;

TEST(Code, DecodesFields) {
    const Code c(0x80 | (5 << 3) | 2);
    EXPECT_TRUE(c.v_intact());
    EXPECT_FALSE(c.h_intact());
    EXPECT_EQ(c.i(), 5);
    EXPECT_EQ(c.j(), 2);
    EXPECT_DOUBLE_EQ(c.xp(), 5.5 / 8);
    EXPECT_DOUBLE_EQ(c.yp(), 2.5 / 8);
}

TEST(Code, MakeRoundTripsEveryByte) {
    for (int b = 0; b < 256; ++b) {
        const Code c(static_cast<std::uint8_t>(b));
        EXPECT_EQ(Code::make(c.v_intact(), c.h_intact(), c.i(), c.j()).bits, b);
    }
}

TEST(Code, DefaultHasNoBoundary) {
    EXPECT_EQ(Code().bits, 0xC0);
    EXPECT_TRUE(Code().v_intact() && Code().h_intact());
}

TEST(Code, PointIndexIsNearestGridStep) {
    for (int k = 0; k < 8; ++k) EXPECT_EQ(Code::point_index(Code::point_offset(k)), k);
    EXPECT_EQ(Code::point_index(-0.2), 0);
    EXPECT_EQ(Code::point_index(1.0), 7);
}
