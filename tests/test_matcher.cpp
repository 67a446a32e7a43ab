#include "videt/stereo/matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_count.hpp"
#include "reference.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

using namespace videt;
using namespace videt::stereo;

namespace {
std::string scene(const std::string& name, const std::string& file) {
    return std::string(VIDET_DATA_DIR) + "/stereo/" + name + "/" + file;
}
}  // namespace

TEST(Matcher, SecondFrameOfTheSameSizeAllocatesNothing) {
    const ImageU8 l = read_gray8(scene("tsukuba", "left.png"));
    const ImageU8 r = read_gray8(scene("tsukuba", "right.png"));
    StereoParams p;
    p.max_disparity = 15;
    for (int threads : {1, 2}) {
        ThreadPool pool(threads);
        StereoMatcher matcher(p, l.width(), l.height(), pool);
        StereoResult result;
        matcher.compute(l, r, result);
        const float* before = result.disparity.data();
        const long count = test::allocations();
        matcher.compute(l, r, result);
        EXPECT_EQ(test::allocations() - count, 0) << threads << " thread(s)";
        EXPECT_EQ(result.disparity.data(), before);
    }
}

TEST(Matcher, AnyThreadCountGivesTheSameMaps) {
    const ImageU8 l = read_gray8(scene("teddy", "left.png"));
    const ImageU8 r = read_gray8(scene("teddy", "right.png"));
    StereoParams p;
    p.max_disparity = 53;
    StereoResult reference;
    {
        ThreadPool pool(1);
        StereoMatcher(p, l.width(), l.height(), pool).compute(l, r, reference);
    }
    // Several frames per matcher: after each frame the bands are resized to their threads'
    // speeds, so later frames are cut at other rows.
    for (int threads : {2, 3, 5}) {
        ThreadPool pool(threads);
        StereoMatcher matcher(p, l.width(), l.height(), pool);
        for (int frame = 0; frame < 6; ++frame) {
            StereoResult result;
            matcher.compute(l, r, result);
            EXPECT_TRUE(result.disparity == reference.disparity) << threads << " threads, frame " << frame;
            EXPECT_TRUE(result.semi_dense == reference.semi_dense) << threads << " threads, frame " << frame;
            EXPECT_TRUE(result.rejection == reference.rejection) << threads << " threads, frame " << frame;
        }
    }
}

TEST(Matcher, RandomDotPairWithAConstantShiftIsRecoveredExactly) {
    const int w = 120, h = 80, shift = 9;
    const ImageU8 base = test::random_image(w + 2 * shift, h, 77);
    ImageU8 l(w, h), r(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            l(x, y) = base(x + shift, y);
            r(x, y) = base(x + 2 * shift, y);  // right(x) = left(x + shift)
        }
    StereoParams p;
    p.max_disparity = 20;
    ThreadPool pool(2);
    StereoMatcher matcher(p, w, h, pool);
    StereoResult result;
    matcher.compute(l, r, result);
    int correct = 0;
    for (int y = 0; y < h; ++y)
        for (int x = shift; x < w; ++x) correct += result.disparity(x, y) == float(shift);
    EXPECT_GT(correct, (w - shift) * h * 98 / 100);
    for (std::size_t i = 0; i < result.disparity.size(); ++i) ASSERT_TRUE(std::isfinite(result.disparity.data()[i]));
}

TEST(Matcher, EveryRejectedSemiDensePixelHasAReason) {
    const ImageU8 l = read_gray8(scene("cones", "left.png"));
    const ImageU8 r = read_gray8(scene("cones", "right.png"));
    StereoParams p;
    p.max_disparity = 55;
    p.min_disparity = 4;
    ThreadPool pool(2);
    StereoResult res;
    StereoMatcher(p, l.width(), l.height(), pool).compute(l, r, res);
    int counts[5] = {};
    for (std::size_t i = 0; i < res.rejection.size(); ++i) {
        const int reason = res.rejection.data()[i];
        ASSERT_LE(reason, 4);
        counts[reason]++;
        EXPECT_EQ(reason == 0, std::isfinite(res.semi_dense.data()[i]));
    }
    EXPECT_EQ(counts[static_cast<int>(Rejection::border)], 4 * l.height());  // x < min disparity
    for (int k = 2; k <= 4; ++k) EXPECT_GT(counts[k], 0) << k;
    for (int x = 0; x < l.width(); ++x) EXPECT_EQ(res.rejection(x, 100) == 1, x < 4);
}

TEST(Matcher, LeftRightToleranceIsTheOneAsked) {
    // On a real scene every px of tolerance lets more pixels through the left-right check: the
    // counts of left-right rejections fall strictly from 0 to 3 px, and with the check off there
    // are none.
    const ImageU8 l = read_gray8(scene("teddy", "left.png"));
    const ImageU8 r = read_gray8(scene("teddy", "right.png"));
    StereoParams p;
    p.max_disparity = 53;
    ThreadPool pool(2);
    auto left_right_rejections = [&](const StereoParams& params) {
        StereoResult res;
        StereoMatcher(params, l.width(), l.height(), pool).compute(l, r, res);
        long n = 0;
        for (std::size_t i = 0; i < res.rejection.size(); ++i)
            n += res.rejection.data()[i] == static_cast<std::uint8_t>(Rejection::left_right);
        return n;
    };
    long previous = -1;
    for (int tolerance : {0, 1, 2, 3}) {
        p.left_right_tolerance_px = tolerance;
        const long n = left_right_rejections(p);
        if (previous >= 0) {
            EXPECT_LT(n, previous) << "tolerance " << tolerance;
        }
        EXPECT_GT(n, 0) << "tolerance " << tolerance;
        previous = n;
    }
    p.left_right_check = false;
    EXPECT_EQ(left_right_rejections(p), 0);
}

TEST(Matcher, RefusesBadParametersAndInputs) {
    ThreadPool pool(1);
    StereoParams p;
    auto expect_error = [&](const StereoParams& params, const std::string& needle) {
        try {
            StereoMatcher m(params, 100, 50, pool);
            FAIL() << "no error for " << needle;
        } catch (const ParameterError& e) {  // the library names its parameter
            EXPECT_EQ(e.parameter(), needle) << e.what();
        }
    };
    p.max_disparity = 100;
    expect_error(p, "StereoParams::max_disparity");
    p = StereoParams{};
    p.window = 8;
    expect_error(p, "StereoParams::window");
    p.window = 17;
    expect_error(p, "StereoParams::window");
    p = StereoParams{};
    p.min_disparity = 30;
    p.max_disparity = 20;
    expect_error(p, "StereoParams::max_disparity");
    p = StereoParams{};
    p.median_window = 4;
    expect_error(p, "StereoParams::median_window");

    p = StereoParams{};
    p.max_disparity = 20;
    StereoMatcher m(p, 100, 50, pool);
    StereoResult res;
    EXPECT_THROW(m.compute(ImageU8(100, 50), ImageU8(101, 50), res), Error);
    EXPECT_THROW(m.compute(ImageU8(90, 50), ImageU8(90, 50), res), Error);
    EXPECT_THROW(m.compute(ImageU8(100, 50, 3), ImageU8(100, 50, 3), res), Error);
}
