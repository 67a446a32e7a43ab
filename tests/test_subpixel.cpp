#include "videt/stereo/subpixel.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "reference.hpp"
#include "videt/stereo/matcher.hpp"

using namespace videt;
using namespace videt::stereo;

TEST(Subpixel, EquiangularFitOfAVShapedCost) {
    // cost(d) = 8 |d - m| sampled at -1, 0, 1 for true minima m in quarter steps.
    for (int q = -2; q <= 2; ++q) {
        const double m = q / 4.0;
        auto c = [&](int d) { return static_cast<int>(std::lround(8 * std::fabs(d - m) * 10)); };
        EXPECT_EQ(subpixel_offset_quarters(c(-1), c(0), c(1)), q) << m;
    }
    EXPECT_EQ(subpixel_offset_quarters(50, 50, 50), 0);  // flat
    EXPECT_EQ(subpixel_offset_quarters(40, 10, 40), 0);  // symmetric
}

TEST(Subpixel, MatcherRecoversAQuarterPixelShiftOfASmoothTexture) {
    const test::SmoothTexture tex(42);
    const int w = 160, h = 120;
    const double shift = 3.25;
    ImageU8 left(w, h), right(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            left(x, y) = static_cast<std::uint8_t>(std::lround(tex(x, y)));
            right(x, y) = static_cast<std::uint8_t>(std::lround(tex(x + shift, y)));
        }
    StereoParams p;
    p.max_disparity = 15;
    ThreadPool pool(1);
    StereoMatcher matcher(p, w, h, pool);
    StereoResult r;
    matcher.compute(left, right, r);
    double sum = 0;
    int n = 0, exact = 0;
    for (int y = 10; y < h - 10; ++y)
        for (int x = 30; x < w - 10; ++x) {
            const float d = r.semi_dense(x, y);
            if (!std::isfinite(d)) continue;
            sum += d;
            ++n;
            exact += d == 3.25f;
        }
    ASSERT_GT(n, (h - 20) * (w - 40) * 9 / 10);  // nearly all interior pixels matched
    EXPECT_NEAR(sum / n, shift, 0.1);
    EXPECT_GT(exact, n / 2);  // and most land on the exact quarter
    // Without refinement the answer is an integer.
    p.subpixel = false;
    StereoMatcher integer(p, w, h, pool);
    integer.compute(left, right, r);
    for (int y = 10; y < h - 10; ++y)
        for (int x = 30; x < w - 10; ++x)
            if (std::isfinite(r.semi_dense(x, y))) {
                ASSERT_EQ(r.semi_dense(x, y), std::round(r.semi_dense(x, y)));
            }
}
