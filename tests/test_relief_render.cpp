// The software renderer (framing, z-buffer, shading, texture) and the disparity preview.
#include "videt/relief/render.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "relief_support.hpp"
#include "videt/error.hpp"

using namespace videt;
using namespace videt::relief;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

int count_pixels(const ImageU8& image, auto&& predicate) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) n += predicate(image(x, y, 0), image(x, y, 1), image(x, y, 2));
    return n;
}

bool is_background(int r, int g, int b) { return r == 255 && g == 255 && b == 255; }

// Left half near and red, right half far and blue.
void step_scene(ImageF32& disparity, ImageU8& texture) {
    disparity = ImageF32(64, 48, 1);
    texture = ImageU8(64, 48, 3, 0);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            const bool near = x < 32;
            disparity(x, y) = near ? 40.0f : 10.0f;
            texture(x, y, near ? 0 : 2) = 255;
        }
}

}  // namespace

TEST(ReliefRender, DrawsTheTexturedModelFramedAndDeterministic) {
    ReliefParams p;
    p.step_px = 2;
    const ReliefModel m = ReliefModel::build(relief_test::load_gt_disparity("teddy"), p);
    const ImageU8 texture = relief_test::load_left("teddy");
    RenderOptions o;
    o.width_px = 200;
    o.height_px = 150;
    const ImageU8 a = render_relief(m, texture, o);
    ASSERT_EQ(a.width(), 200);
    ASSERT_EQ(a.height(), 150);
    ASSERT_EQ(a.channels(), 3);
    EXPECT_EQ(a, render_relief(m, texture, o));
    const int model_pixels = 200 * 150 - count_pixels(a, is_background);
    EXPECT_GT(model_pixels, 200 * 150 / 5);
    EXPECT_LT(model_pixels, 200 * 150 * 9 / 10);
    EXPECT_FALSE(is_background(a(100, 75, 0), a(100, 75, 1), a(100, 75, 2)));  // the model is centred
    // Framed with a margin: the border rows and columns are background.
    for (int x = 0; x < 200; ++x) EXPECT_TRUE(is_background(a(x, 0, 0), a(x, 0, 1), a(x, 0, 2)));
    for (int y = 0; y < 150; ++y) EXPECT_TRUE(is_background(a(0, y, 0), a(0, y, 1), a(0, y, 2)));
    // Without a texture: gray.
    const ImageU8 plain = render_relief(m, {}, o);
    EXPECT_EQ(count_pixels(plain, [](int r, int g, int b) { return r != g || g != b; }), 0);
}

TEST(ReliefRender, NearSurfacesHideFarOnes) {
    ImageF32 d;
    ImageU8 texture;
    step_scene(d, texture);
    const ReliefModel m = ReliefModel::build(d, ReliefParams{});
    auto blue = [](int r, int, int b) { return b > 40 && r < 20; };
    auto red = [](int r, int, int b) { return r > 40 && b < 20; };
    RenderOptions o;
    o.width_px = 160;
    o.height_px = 120;
    o.pitch_deg = 0.0;
    // From the left the near red half stands in front of the far blue half and hides part of it.
    o.yaw_deg = -70.0;
    const ImageU8 from_left = render_relief(m, texture, o);
    o.yaw_deg = 70.0;
    const ImageU8 from_right = render_relief(m, texture, o);
    EXPECT_LT(count_pixels(from_left, blue), count_pixels(from_right, blue) / 2);
    EXPECT_GT(count_pixels(from_left, red), 0);
}

TEST(ReliefRender, LambertShadingFollowsTheSlope) {
    // A ramp rising to the right: its normal leans to −x; lit from the upper left it is brighter
    // than the flat model.
    ImageF32 flat(40, 30, 1, 20.0f), ramp(40, 30, 1);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) ramp(x, y) = 10.0f + x;
    RenderOptions o;
    o.width_px = 80;
    o.height_px = 60;
    o.yaw_deg = 0.0;
    o.pitch_deg = 0.0;
    o.supersample = 1;  // no edge blending: every pixel is the model's or the background's
    ReliefParams p;
    p.height_mm = 60.0;
    const ImageU8 a = render_relief(ReliefModel::build(flat, p), {}, o);
    const ImageU8 b = render_relief(ReliefModel::build(ramp, p), {}, o);
    // Flat and seen from the front: one uniform level.
    const int level = a(40, 30, 0);
    EXPECT_EQ(count_pixels(a, [&](int r, int, int) { return r != level && r != 255; }), 0);
    EXPECT_GT(b(40, 30, 0), level);
}

TEST(ReliefRender, BadOptionsThrow) {
    const ReliefModel m = ReliefModel::build(ImageF32(8, 8, 1, 5.0f), ReliefParams{});
    RenderOptions o;
    o.width_px = 4;
    EXPECT_THROW(render_relief(m, {}, o), Error);
    EXPECT_THROW(render_relief(ReliefModel(), {}, RenderOptions{}), Error);
}

TEST(ReliefRender, DisparityPreviewUses255LevelsBrighterNearer) {
    ImageF32 d(4, 1, 1);
    d(0, 0) = 10.0f, d(1, 0) = 30.0f, d(2, 0) = 20.0f, d(3, 0) = kInf;
    const ImageU8 preview = disparity_preview(d);
    EXPECT_EQ(preview(0, 0), 1);
    EXPECT_EQ(preview(1, 0), 255);
    EXPECT_EQ(preview(2, 0), 128);
    EXPECT_EQ(preview(3, 0), 0);
    const ImageU8 teddy = disparity_preview(relief_test::load_gt_disparity("teddy"));
    const ImageU8 gt = read_gray8(relief_test::scene_dir("teddy") + "/gt.png");
    for (std::size_t k = 0; k < gt.size(); ++k) ASSERT_EQ(teddy.data()[k] == 0, gt.data()[k] == 0);
}
