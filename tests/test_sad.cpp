#include "videt/stereo/sad.hpp"

#include <gtest/gtest.h>

#include "reference.hpp"

using namespace videt;
using namespace videt::stereo;

class Sad : public ::testing::TestWithParam<SimdLevel> {
protected:
    void SetUp() override {
        if (!simd_supported(GetParam())) GTEST_SKIP() << simd_name(GetParam()) << " not supported by this CPU";
    }
};

TEST_P(Sad, EveryCostEqualsTheBruteForceWindowSum) {
    // Truncations whose largest cost (window^2 T) fits a byte and others that need 16 bits.
    struct Case { int w, h, min_d, max_d, window, truncation; };
    for (const Case c : {Case{41, 17, 0, 12, 3, 28}, Case{23, 29, 0, 22, 9, 3}, Case{50, 12, 5, 40, 5, 10},
                         Case{19, 7, 3, 3, 15, 255}, Case{70, 9, 0, 63, 7, 5}, Case{64, 8, 0, 63, 9, 255},
                         Case{300, 6, 2, 161, 9, 3}, Case{47, 9, 0, 31, 11, 2}, Case{90, 7, 0, 40, 9, 4},
                         // an odd count in chunks of the row, a width no multiple of 8
                         Case{333, 5, 1, 171, 9, 3}, Case{333, 5, 1, 171, 9, 255}}) {
        const ImageU8 l = test::random_image(c.w, c.h, 1u + c.w);
        const ImageU8 r = test::random_image(c.w, c.h, 2u + c.h);
        SadRowCost sad;
        sad.configure(c.w, c.h, c.min_d, c.max_d, c.window, c.truncation, GetParam());
        // AVX2 and AVX-512 keep costs that fit a byte (window^2 T <= 255) in byte planes; for the
        // others AVX2 has 16-bit planes, AVX-512 lanes up to 128 disparities and planes beyond:
        // all are checked.
        const bool vector = GetParam() == SimdLevel::avx2 || GetParam() == SimdLevel::avx512;
        const bool bytes = c.window * c.window * c.truncation <= 255;
        EXPECT_EQ(sad.byte_layout(), vector && bytes);
        EXPECT_EQ(sad.lane_layout(), GetParam() == SimdLevel::avx512 && !bytes && c.max_d - c.min_d + 1 <= 128);
        for (int y = 0; y < c.h; ++y) {
            if (y == 0) sad.start(l, r, 0); else sad.next();
            for (int x = 0; x < c.w; ++x)
                for (int d = c.min_d; d <= c.max_d; ++d)
                    ASSERT_EQ(sad.cost(x, d - c.min_d), test::brute_sad(l, r, c.window / 2, x, y, d, c.truncation))
                        << c.w << "x" << c.h << " window " << c.window << " truncation " << c.truncation << " at " << x
                        << "," << y << " d " << d;
        }
    }
}

TEST_P(Sad, StartInTheMiddleEqualsRunningDown) {
    const ImageU8 l = test::random_image(30, 30, 5), r = test::random_image(30, 30, 6);
    SadRowCost a, b;
    a.configure(30, 30, 0, 15, 7, 5, GetParam());
    b.configure(30, 30, 0, 15, 7, 5, GetParam());
    a.start(l, r, 0);
    for (int y = 1; y <= 20; ++y) a.next();
    b.start(l, r, 20);
    for (int x = 0; x < 30; ++x)
        for (int k = 0; k < 16; ++k) ASSERT_EQ(a.cost(x, k), b.cost(x, k));
}

TEST_P(Sad, LargestWindowOfSaturatedContrastFitsSixteenBits) {
    // Alternating 0/255 columns against its negative: every difference is 255.
    ImageU8 l(40, 20), r(40, 20);
    for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x) {
            l(x, y) = (x % 2) ? 255 : 0;
            r(x, y) = (x % 2) ? 0 : 255;
        }
    SadRowCost sad;
    sad.configure(40, 20, 0, 0, 15, 255, GetParam());
    sad.start(l, r, 10);
    EXPECT_EQ(sad.cost(20, 0), 255 * 225);
    // Truncated: each pixel adds T, up to the largest costs that fit a byte.
    for (const auto& [window, truncation] : {std::pair{9, 3}, std::pair{11, 2}, std::pair{3, 28}, std::pair{15, 17}}) {
        sad.configure(40, 20, 0, 0, window, truncation, GetParam());
        sad.start(l, r, 10);
        for (int y = 11; y < 16; ++y) sad.next();
        EXPECT_EQ(sad.cost(20, 0), truncation * window * window) << "window " << window << " truncation " << truncation;
    }
}

INSTANTIATE_TEST_SUITE_P(EverySimdLevel, Sad,
                         ::testing::Values(SimdLevel::scalar, SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512),
                         [](const auto& info) { return std::string(simd_name(info.param)); });
