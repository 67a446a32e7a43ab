#include "videt/stereo/regularise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "reference.hpp"

using namespace videt;
using namespace videt::stereo;

namespace {
constexpr std::int16_t kU = kInvalidDisparity;
}

TEST(Regularise, MedianEqualsBruteForceWithUnknownAsSmallestOnEverySimdLevel) {
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> v(-1, 200);
    std::vector<std::int16_t> scratch(3 * 64);
    for (auto [window, level, w] : {std::tuple{3, SimdLevel::scalar, 23}, {3, SimdLevel::sse2, 37}, {3, SimdLevel::avx2, 64},
                                    {3, SimdLevel::avx512, 61}, {3, SimdLevel::avx512, 2}, {3, SimdLevel::avx2, 1},
                                    {5, SimdLevel::best, 23}}) {
        if (!simd_supported(level)) continue;
        DisparityQ in(w, 17), out(w, 17);
        for (std::size_t i = 0; i < in.size(); ++i) in.data()[i] = static_cast<std::int16_t>(std::max(-1, v(rng)));
        median_filter_rows(in, window, 0, 17, out, scratch.data(), level);
        const int r = window / 2;
        for (int y = 0; y < 17; ++y)
            for (int x = 0; x < w; ++x) {
                std::vector<int> values;
                for (int j = -r; j <= r; ++j)
                    for (int i = -r; i <= r; ++i)
                        values.push_back(in(test::clamp_index(x + i, w), test::clamp_index(y + j, 17)));
                std::sort(values.begin(), values.end());
                ASSERT_EQ(out(x, y), values[values.size() / 2]) << simd_name(level) << " window " << window;
            }
    }
}

TEST(Regularise, MedianRemovesAnIsolatedMatchAndClosesAPinhole) {
    DisparityQ in(9, 9, 1, kU), out(9, 9);
    in(4, 4) = 80;  // lone match
    std::vector<std::int16_t> scratch(27);
    median_filter_rows(in, 3, 0, 9, out, scratch.data());
    EXPECT_EQ(out(4, 4), kU);
    DisparityQ plane(9, 9, 1, 40);
    plane(4, 4) = kU;  // pinhole
    median_filter_rows(plane, 3, 0, 9, out, scratch.data());
    EXPECT_EQ(out(4, 4), 40);
}

TEST(Regularise, FillInterpolatesAHoleInsideAPlane) {
    // A slanted plane: d = 20 + 0.125 x px (quarters: 80 + x / 2), hole over x in [30, 45).
    std::vector<std::int16_t> row(80);
    for (int x = 0; x < 80; ++x) row[x] = static_cast<std::int16_t>(80 + x / 2);
    std::vector<std::int16_t> truth = row;
    std::fill(row.begin() + 30, row.begin() + 45, kU);
    fill_row(row.data(), 80, 0.25);
    for (int x = 30; x < 45; ++x) EXPECT_LE(std::abs(row[x] - truth[x]), 1) << x;  // within 1/4 px
}

TEST(Regularise, FillTakesTheBackgroundSideOfAnOcclusionAndKeepsTheEdge) {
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

TEST(Regularise, FillExtendsRunsAtTheRowEndsAndLeavesEmptyRowsToTheVerticalPass) {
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

TEST(Regularise, SeparableMedianEqualsBruteForceOnEverySimdLevel) {
    std::mt19937 rng(17);
    std::uniform_int_distribution<int> v(-1, 300);
    for (SimdLevel level : {SimdLevel::scalar, SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512}) {
        if (!simd_supported(level)) continue;
        for (auto [w, h, window] : {std::tuple{71, 23, 15}, {40, 19, 3}, {7, 30, 9}, {33, 5, 11}, {1, 4, 5}}) {
            DisparityQ in(w, h), mid(w, h), out(w, h);
            for (std::size_t i = 0; i < in.size(); ++i) in.data()[i] = static_cast<std::int16_t>(v(rng));
            std::vector<std::int16_t> scratch(static_cast<std::size_t>(horizontal_median_scratch(w, window)));
            vertical_median_rows(in, window, 0, h, mid, level);
            horizontal_median_rows(mid, window, 0, h, out, scratch.data(), level);
            const int r = window / 2;
            auto median = [&](auto at) {
                std::vector<int> values;
                for (int i = -r; i <= r; ++i) values.push_back(at(i));
                std::nth_element(values.begin(), values.begin() + r, values.end());
                return values[static_cast<std::size_t>(r)];
            };
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    ASSERT_EQ(mid(x, y), median([&](int i) { return in(x, test::clamp_index(y + i, h)); }))
                        << simd_name(level) << " " << w << "x" << h << " window " << window;
                    ASSERT_EQ(out(x, y), median([&](int i) { return mid(test::clamp_index(x + i, w), y); }))
                        << simd_name(level) << " " << w << "x" << h << " window " << window;
                }
        }
    }
}

TEST(Regularise, SeparableMedianKeepsAStepEdgeAndRemovesAStreak) {
    // A vertical step at x = 30 (40 -> 120 quarters) and a one-row streak of wrong fill values.
    DisparityQ in(60, 40), mid(60, 40), out(60, 40);
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 60; ++x) in(x, y) = x < 30 ? 40 : 120;
    for (int x = 10; x < 25; ++x) in(x, 20) = 90;
    std::vector<std::int16_t> scratch(static_cast<std::size_t>(horizontal_median_scratch(60, 15)));
    vertical_median_rows(in, 15, 0, 40, mid);
    horizontal_median_rows(mid, 15, 0, 40, out, scratch.data());
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 60; ++x) ASSERT_EQ(out(x, y), x < 30 ? 40 : 120) << x << "," << y;
}
