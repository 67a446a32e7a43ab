// relief_from_pair: one call from a stereo pair to its relief model gives what the two steps
// give (the matcher, then ReliefModel::build of its dense map), and refuses bad input by name.
#include "videt/pipeline/pair_to_relief.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "videt/error.hpp"
#include "videt/synthetic.hpp"

using namespace videt;

namespace {

// Bit for bit, NaN heights (dropped vertices) included.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_model(const relief::ReliefModel& a, const relief::ReliefModel& b) {
    ASSERT_EQ(a.columns(), b.columns());
    ASSERT_EQ(a.rows(), b.rows());
    EXPECT_EQ(a.step_px(), b.step_px());
    EXPECT_EQ(a.spacing_mm(), b.spacing_mm());
    EXPECT_EQ(a.stats().samples, b.stats().samples);
    EXPECT_EQ(a.stats().invalid_samples, b.stats().invalid_samples);
    EXPECT_EQ(a.stats().filled_samples, b.stats().filled_samples);
    EXPECT_EQ(a.stats().dropped_cells, b.stats().dropped_cells);
    EXPECT_EQ(a.stats().triangles, b.stats().triangles);
    int differing = 0;
    for (int j = 0; j < a.rows(); ++j)
        for (int i = 0; i < a.columns(); ++i) {
            const float da = a.vertex_disparity_px(i, j), db = b.vertex_disparity_px(i, j);
            differing += !same_bits(a.vertex_height_mm(i, j), b.vertex_height_mm(i, j)) ||
                         std::memcmp(&da, &db, sizeof da) != 0;
        }
    EXPECT_EQ(differing, 0) << "of " << a.columns() * a.rows() << " vertices";
}

}  // namespace

TEST(PairToRelief, OneCallEqualsTheMatcherThenTheBuilder) {
    const SyntheticFrame frame = render_synthetic(textured_planes_scene(160, 120, 20, 7));
    stereo::StereoParams sp;
    sp.max_disparity = 23;
    sp.window = 7;
    relief::ReliefParams rp;  // not the defaults: each must reach the builder
    rp.step_px = 2;
    rp.width_mm = 120.0;
    rp.height_mm = 18.0;
    rp.invalid = relief::InvalidSamples::drop_cells;

    ThreadPool pool(2);
    stereo::StereoMatcher matcher(sp, 160, 120, pool);
    stereo::StereoResult result;
    matcher.compute(frame.left, frame.right, result);
    const relief::ReliefModel two_steps = relief::ReliefModel::build(result.disparity, rp);
    ASSERT_FALSE(two_steps.empty());

    expect_same_model(pipeline::relief_from_pair(frame.left, frame.right, sp, rp, pool), two_steps);
    expect_same_model(pipeline::relief_from_pair(frame.left, frame.right, sp, rp), two_steps);  // its own pool
}

TEST(PairToRelief, BadInputIsRefusedByName) {
    const SyntheticFrame frame = render_synthetic(textured_planes_scene(96, 64, 10, 3));
    relief::ReliefParams rp;
    rp.step_px = 0;
    try {
        pipeline::relief_from_pair(frame.left, frame.right, {}, rp);
        FAIL() << "step 0 accepted";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.parameter(), "ReliefParams::step_px") << e.what();
    }
    stereo::StereoParams sp;
    sp.window = 4;  // even
    try {
        pipeline::relief_from_pair(frame.left, frame.right, sp, {});
        FAIL() << "an even window accepted";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.parameter(), "StereoParams::window") << e.what();
    }
    const ImageU8 narrower(80, 64);
    EXPECT_THROW(pipeline::relief_from_pair(frame.left, narrower), Error);
}
