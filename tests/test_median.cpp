#include "videt/stereo/median.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "reference.hpp"

using namespace videt;
using namespace videt::stereo;

namespace {
constexpr std::int16_t kU = kInvalidDisparity;
}

TEST(Median, EqualsBruteForceWithUnknownAsSmallestOnEverySimdLevel) {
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

TEST(Median, RemovesAnIsolatedMatchAndClosesAPinhole) {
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
