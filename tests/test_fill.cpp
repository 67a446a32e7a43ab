#include "videt/stereo/fill.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

using namespace videt::stereo;

namespace {
constexpr std::int16_t kU = kInvalidDisparity;
}

TEST(Fill, InterpolatesAHoleInsideAPlane) {
    // A slanted plane: d = 20 + 0.125 x px (quarters: 80 + x / 2), hole over x in [30, 45).
    std::vector<std::int16_t> row(80);
    for (int x = 0; x < 80; ++x) row[x] = static_cast<std::int16_t>(80 + x / 2);
    std::vector<std::int16_t> truth = row;
    std::fill(row.begin() + 30, row.begin() + 45, kU);
    fill_row(row.data(), 80, 0.25);
    for (int x = 30; x < 45; ++x) EXPECT_LE(std::abs(row[x] - truth[x]), 1) << x;  // within 1/4 px
}

TEST(Fill, TakesTheBackgroundSideOfAnOcclusionAndKeepsTheEdge) {
    // Background 10 px on the left, foreground 30 px from x = 60, occluded hole [48, 60).
    std::vector<std::int16_t> row(100);
    for (int x = 0; x < 100; ++x) row[x] = x < 60 ? 40 : 120;
    std::fill(row.begin() + 48, row.begin() + 60, kU);
    fill_row(row.data(), 100, 0.25);
    for (int x = 48; x < 60; ++x) EXPECT_EQ(row[x], 40) << x;
    // The step stays where it was: within 1 px of x = 60.
    int edge = -1;
    for (int x = 1; x < 100; ++x)
        if (row[x] - row[x - 1] > 40) edge = x;
    EXPECT_NEAR(edge, 60, 1);
    // Mirrored (foreground on the left): still the background value, the smaller disparity.
    std::vector<std::int16_t> mirror(100);
    for (int x = 0; x < 100; ++x) mirror[x] = x < 40 ? 120 : 40;
    std::fill(mirror.begin() + 40, mirror.begin() + 52, kU);
    fill_row(mirror.data(), 100, 0.25);
    for (int x = 40; x < 52; ++x) EXPECT_EQ(mirror[x], 40);
}

TEST(Fill, ExtendsRunsAtTheRowEndsAndLeavesEmptyRowsToTheVerticalPass) {
    std::vector<std::int16_t> row{kU, kU, 12, 16, kU, kU};
    fill_row(row.data(), 6, 0.25);
    EXPECT_EQ(row, (std::vector<std::int16_t>{12, 12, 12, 16, 16, 16}));
    DisparityQ map(4, 5, 1, kU);
    for (int x = 0; x < 4; ++x) {
        map(x, 1) = 20;
        map(x, 4) = static_cast<std::int16_t>(8 + x);
    }
    for (int y = 0; y < 5; ++y) fill_row(map.row(y), 4, 0.25);
    fill_empty_rows(map);
    for (int x = 0; x < 4; ++x) {
        EXPECT_EQ(map(x, 0), 20);  // from the row below
        EXPECT_EQ(map(x, 2), 20);  // nearer to row 1
        EXPECT_EQ(map(x, 3), 8 + x);  // nearer to row 4
    }
}
