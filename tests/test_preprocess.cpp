#include "videt/stereo/preprocess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "reference.hpp"
#include "videt/simd.hpp"

using namespace videt;
using namespace videt::stereo;

TEST(Preprocess, BoxSumsEqualBruteForceAtEveryPixel) {
    // Radii of both the one-pass (up to 7) and the doubling window sums.
    for (auto [w, h, r] : {std::tuple{37, 23, 1}, {17, 31, 3}, {64, 5, 4}, {5, 9, 7}, {1, 1, 2}, {41, 12, 8}, {70, 9, 15}}) {
        const ImageU8 img = test::random_image(w, h, static_cast<std::uint32_t>(w * 131 + h));
        BoxSumRows box;
        for (int y = 0; y < h; ++y) {
            if (y == 0) box.start(img, r, 0); else box.next();
            for (int x = 0; x < w; ++x) {
                std::uint64_t s, s2;
                test::brute_box_sum(img, r, x, y, s, s2);
                ASSERT_EQ(box.sum()[x], s) << w << "x" << h << " r" << r << " at " << x << "," << y;
                ASSERT_EQ(box.sum_sq()[x], s2);
            }
        }
    }
}

TEST(Preprocess, StartingMidImageMatchesRunningFromTheTop) {
    const ImageU8 img = test::random_image(40, 30, 7);
    BoxSumRows a, b;
    a.start(img, 2, 0);
    for (int y = 1; y <= 17; ++y) a.next();
    b.start(img, 2, 17);
    for (int x = 0; x < 40; ++x) EXPECT_EQ(a.sum()[x], b.sum()[x]);
}

TEST(Preprocess, MeanAndVarianceEqualBruteForce) {
    const ImageU8 img = test::random_image(29, 21, 3);
    ImageF32 mean, var;
    box_mean_variance(img, 5, mean, var);
    for (int y = 0; y < 21; ++y)
        for (int x = 0; x < 29; ++x) {
            std::uint64_t s, s2;
            test::brute_box_sum(img, 2, x, y, s, s2);
            const double m = s / 25.0;
            EXPECT_NEAR(mean(x, y), m, 1e-4);
            EXPECT_NEAR(var(x, y), s2 / 25.0 - m * m, 1e-2);
        }
}

TEST(Preprocess, NormalisedIsGrayMinusRoundedMeanAndTextureIsVarianceThreshold) {
    const ImageU8 img = test::random_image(33, 19, 11);
    ImageU8 norm(33, 19), tex(33, 19);
    BoxSumRows box;
    const double threshold = 5000.0;  // near the median variance of uniform noise (~5461)
    preprocess_rows(img, 7, threshold, 0, 19, box, norm, &tex);
    int textured = 0;
    for (int y = 0; y < 19; ++y)
        for (int x = 0; x < 33; ++x) {
            std::uint64_t s, s2;
            test::brute_box_sum(img, 3, x, y, s, s2);
            const int mean = static_cast<int>(std::floor(s / 49.0 + 0.5));
            EXPECT_EQ(norm(x, y), std::clamp(img(x, y) - mean + 128, 0, 255));
            const double var = s2 / 49.0 - (s / 49.0) * (s / 49.0);
            if (std::fabs(var - threshold) > 1e-6) {
                EXPECT_EQ(tex(x, y), var >= threshold ? 1 : 0) << var;
            }
            textured += tex(x, y);
        }
    EXPECT_GT(textured, 0);
    EXPECT_LT(textured, 33 * 19);
}

TEST(Preprocess, FlatImageHasNoTextureAndZeroNormalisedLevel) {
    ImageU8 img(20, 10, 1, 77), norm(20, 10), tex(20, 10);
    BoxSumRows box;
    preprocess_rows(img, 9, 0.5, 0, 10, box, norm, &tex);
    for (std::size_t i = 0; i < img.size(); ++i) {
        EXPECT_EQ(norm.data()[i], 128);
        EXPECT_EQ(tex.data()[i], 0);
    }
}

TEST(Preprocess, FloatRoundedMeanIsExactForEveryWindowAndSum) {
    // The kernels compute round_half_up(s / n) as a truncated float quotient; check every s.
    for (int window = 3; window <= 31; window += 2) {
        const int n = window * window;
        const float inv = 1.0f / float(2 * n);
        for (std::uint32_t s = 0; s <= 255u * n; ++s) {
            const int exact = static_cast<int>((2 * s + n) / (2 * n));
            ASSERT_EQ(static_cast<int>(float(2 * s + std::uint32_t(n)) * inv), exact) << "window " << window << " s " << s;
        }
    }
}

TEST(Preprocess, TextureThresholdIsExactAtEachPixelsOwnVarianceOnEveryLevelAndWindow) {
    // Windows up to 19 take the variance test in 32-bit integers, larger ones in doubles: both
    // must give area * S2 - S^2 >= min_variance * area^2 exactly. Thresholds are set at pixels'
    // own variances and the doubles either side, where a rounding or an off-by-one would show.
    // Gray levels of 0 and 255 only: variances near the largest there is, where 32 bits would
    // not hold the test beyond 19 x 19.
    ImageU8 img = test::random_image(41, 13, 29);
    for (std::size_t i = 0; i < img.size(); ++i) img.data()[i] = img.data()[i] < 128 ? 0 : 255;
    int levels = 0;
    for (const SimdLevel level : {SimdLevel::scalar, SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512}) {
        if (!simd_supported(level)) continue;
        ++levels;
        for (int window = 3; window <= 31; window += 2) {
            const int r = window / 2, n = window * window;
            std::vector<std::int64_t> scaled;  // area * S2 - S^2 of every pixel
            for (int y = 0; y < img.height(); ++y)
                for (int x = 0; x < img.width(); ++x) {
                    std::uint64_t s, s2;
                    test::brute_box_sum(img, r, x, y, s, s2);
                    scaled.push_back(static_cast<std::int64_t>(n * s2) - static_cast<std::int64_t>(s * s));
                }
            int splits = 0;  // thresholds with pixels on both sides
            for (const std::size_t at : {std::size_t{0}, std::size_t{77}, std::size_t{300}, scaled.size() - 1}) {
                const double own = double(scaled[at]) / (double(n) * double(n));
                for (const double variance : {std::nextafter(own, 0.0), own, std::nextafter(own, 1e300)}) {
                    ImageU8 norm(img.width(), img.height()), tex(img.width(), img.height());
                    BoxSumRows box;
                    preprocess_rows(img, window, variance, 0, img.height(), box, norm, &tex, level);
                    const double min_scaled = variance * double(n) * double(n);
                    int ok = 0;
                    for (std::size_t i = 0; i < scaled.size(); ++i) {
                        ASSERT_EQ(tex.data()[i], double(scaled[i]) >= min_scaled ? 1 : 0)
                            << simd_name(level) << " window " << window << " pixel " << i << " variance " << variance;
                        ok += tex.data()[i];
                    }
                    splits += ok > 0 && ok < static_cast<int>(scaled.size());
                }
            }
            EXPECT_GT(splits, 0) << simd_name(level) << " window " << window;
        }
    }
    EXPECT_GE(levels, 2);
}
