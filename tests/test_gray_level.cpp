// gray_level (src/core/gray_level.hpp) against the library's lround, clamped, on every tie and
// a million values around the gray range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "core/gray_level.hpp"

namespace {
std::uint8_t by_lround(float g) { return static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L)); }
}  // namespace

TEST(GrayLevel, EqualsLroundOnEveryHalfAndQuarterStepAroundTheRange) {
    for (int k = -4000; k <= 4000; ++k) {  // -1000 .. 1000 in quarters: every tie x.5 among them
        const float g = static_cast<float>(k) / 4.0f;
        ASSERT_EQ(videt::detail::gray_level(g), by_lround(g)) << g;
    }
}

TEST(GrayLevel, EqualsLroundNextToTheTiesAndOnRandomValues) {
    for (int k = -600; k <= 600; ++k) {  // the floats on either side of each tie k + 0.5
        const float tie = static_cast<float>(k) + 0.5f;
        for (const float g : {std::nextafter(tie, -1e9f), tie, std::nextafter(tie, 1e9f)})
            ASSERT_EQ(videt::detail::gray_level(g), by_lround(g)) << g;
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(-400.0f, 700.0f);
    for (int i = 0; i < 1000000; ++i) {
        const float g = value(rng);
        ASSERT_EQ(videt::detail::gray_level(g), by_lround(g)) << g;
    }
}

TEST(GrayLevel, ClampsLargeAndInfiniteValues) {
    for (const float g : {3e9f, -3e9f, 2147483520.0f, std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(), 1e30f, 255.5f, 256.0f, -0.5f, -0.4999f})
        EXPECT_EQ(videt::detail::gray_level(g), by_lround(g)) << g;
}
