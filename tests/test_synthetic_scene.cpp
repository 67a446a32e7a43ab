// The built-in person scene: determinism, exact ground truth, scripted motion, and VSA's
// accuracy on it (bad > 1 px ≤ 5% against the exact disparity).
#include <gtest/gtest.h>

#include <cmath>

#include "videt/pipeline/synthetic_scene.hpp"
#include "videt/stereo/matcher.hpp"

using namespace videt;
using namespace videt::pipeline;

namespace {

double bad_share(const ImageF32& d, const ImageF32& gt, double threshold) {
    std::int64_t n = 0, bad = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
        if (!std::isfinite(gt.data()[i])) continue;
        ++n;
        if (!std::isfinite(d.data()[i]) || std::fabs(d.data()[i] - gt.data()[i]) > threshold) ++bad;
    }
    return static_cast<double>(bad) / n;
}

}  // namespace

TEST(SyntheticScene, DeterministicForASeed) {
    const DynamicScene scene = person_scene(320, 240, 31, 5);
    SceneRenderer a, b;
    SyntheticFrame fa, fb;
    a.render(scene.at(0.7), 3, fa);
    b.render(scene.at(0.7), 3, fb);
    EXPECT_EQ(fa.left, fb.left);
    EXPECT_EQ(fa.right, fb.right);
    EXPECT_EQ(fa.disparity, fb.disparity);
    SceneRenderer c;
    SyntheticFrame fc;
    c.render(person_scene(320, 240, 31, 6).at(0.7), 3, fc);
    EXPECT_NE(fa.left, fc.left);
}

TEST(SyntheticScene, RightViewIsTheLeftShiftedByTheGroundTruth) {
    // Without noise and with whole-pixel disparities, a left pixel and its match in the right
    // view sample the same surface point: equal gray levels wherever the point is not occluded.
    SyntheticScene s;
    s.width = 200;
    s.height = 100;
    s.background_disparity_top_px = 4;
    s.background_disparity_bottom_px = 4;
    s.noise_gray_levels = 0;
    s.shapes = {{SyntheticShape::Kind::ellipse, 100, 50, 30, 25, 12, 3},
                {SyntheticShape::Kind::rectangle, 140, 40, 15, 20, 20, 4}};
    SceneRenderer r;
    SyntheticFrame f;
    r.render(s, 0, f);
    int checked = 0, equal = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const int d = static_cast<int>(f.disparity(x, y));
            ASSERT_EQ(f.disparity(x, y), static_cast<float>(d));
            if (x - d < 0) continue;
            ++checked;
            if (f.left(x, y) == f.right(x - d, y)) ++equal;
        }
    EXPECT_GT(equal, 0.93 * checked);  // the rest: pixels occluded in the right view
    EXPECT_FLOAT_EQ(f.disparity(100, 50), 12.0f);
    EXPECT_FLOAT_EQ(f.disparity(140, 40), 20.0f);
    EXPECT_FLOAT_EQ(f.disparity(10, 10), 4.0f);
}

TEST(SyntheticScene, TheBoxFollowsItsScript) {
    const DynamicScene scene = person_scene(640, 480, 63);
    const int bx = static_cast<int>(person_scene_box_x_px(640)), by = static_cast<int>(person_scene_box_y_px(480));
    SceneRenderer r;
    SyntheticFrame f;
    r.render(scene.at(0.0), 0, f);
    EXPECT_NEAR(f.disparity(bx, by), 0.60 * 64, 1e-4);
    r.render(scene.at(3.0), 1, f);  // held nearer
    EXPECT_NEAR(f.disparity(bx, by), 0.85 * 64, 1e-4);
    r.render(scene.at(5.0), 2, f);  // held farther
    EXPECT_NEAR(f.disparity(bx, by), 0.35 * 64, 1e-4);
    r.render(scene.at(8.0 + 3.0), 3, f);  // the script repeats every 8 s
    EXPECT_NEAR(f.disparity(bx, by), 0.85 * 64, 1e-4);
    // Steps: a script without interpolation jumps at its keys.
    MovingObject step;
    step.keys = {{0.0, 10, 10, 5}, {1.0, 20, 10, 9}};
    step.smooth = false;
    EXPECT_EQ(step.at(0.99).disparity_px, 5);
    EXPECT_EQ(step.at(1.0).disparity_px, 9);
}

TEST(SyntheticScene, VsaBadOver1pxAtMost5Percent) {
    // 640x480 with disparities 0..63 (the default stereo range), at rest and while the box moves.
    const DynamicScene scene = person_scene(640, 480, 63);
    stereo::StereoParams params;
    ThreadPool pool(1);
    stereo::StereoMatcher matcher(params, 640, 480, pool);
    stereo::StereoResult result;
    SceneRenderer r;
    SyntheticFrame f;
    for (double t : {0.0, 2.0, 3.0, 5.0, 6.0}) {
        r.render(scene.at(t), static_cast<std::int64_t>(t * 30), f);
        matcher.compute(f.left, f.right, result);
        const double bad = bad_share(result.disparity, f.disparity, 1.0);
        EXPECT_LE(bad, 0.05) << "t = " << t << " s";
        std::printf("t = %.1f s: bad > 1 px %.2f%%\n", t, 100 * bad);
    }
}

TEST(SyntheticSource, FramesCarryTimeAndGroundTruth) {
    SyntheticSource source(person_scene(160, 120, 15), 25.0, "person");
    StereoFrame frame;
    ASSERT_TRUE(source.next(frame));
    ASSERT_TRUE(source.next(frame));
    EXPECT_EQ(frame.index, 1);
    EXPECT_DOUBLE_EQ(frame.source_time_s, 1.0 / 25.0);
    EXPECT_EQ(frame.left.width(), 160);
    EXPECT_EQ(frame.ground_truth_px.width(), 160);
    EXPECT_EQ(frame.ground_truth_px.height(), 120);
}

// The renderer keeps the rows no changed shape touches from the last frame: every frame must
// still equal a fresh renderer's, with shapes moving up, down and sideways, changing size and
// disparity, leaving the view and coming back.
TEST(SceneRenderer, KeptRowsEqualAFreshRendering) {
    SyntheticScene scene = person_scene(160, 120, 15).still;
    scene.shapes.push_back({SyntheticShape::Kind::ellipse, 80, 20, 12, 9, 12, 91});
    scene.shapes.push_back({SyntheticShape::Kind::rectangle, 30, 90, 10, 6, 10, 92});
    SceneRenderer kept;
    SyntheticFrame a, b;
    for (int k = 0; k < 40; ++k) {
        SyntheticShape& moving = scene.shapes[scene.shapes.size() - 2];
        moving.center_y_px = 20 + 3.0 * k;  // down the view
        moving.center_x_px = 80 + 7.0 * std::sin(0.4 * k);
        moving.disparity_px = 12 + (k % 3);
        SyntheticShape& other = scene.shapes.back();
        other.center_y_px = k < 20 ? 90 - 4.0 * k : 140 - 2.0 * k;  // up, out of the view's top, back
        other.half_height_px = 6 + (k % 5);
        kept.render(scene, k, a);
        SceneRenderer fresh;
        fresh.render(scene, k, b);
        ASSERT_TRUE(a.left == b.left) << "frame " << k;
        ASSERT_TRUE(a.right == b.right) << "frame " << k;
        ASSERT_TRUE(a.disparity == b.disparity) << "frame " << k;
    }
}
