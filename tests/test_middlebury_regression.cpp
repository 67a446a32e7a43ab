// Regression guard on the Middlebury scenes with the default parameters: fails when a scene's
// bad > 1 px (all ground-truth pixels, holes counted as bad) rises more than 1 point above the
// figure recorded in docs/stereo.md, or the 13-scene mean passes the 18% target.
#include <gtest/gtest.h>

#include <map>

#include "videt/eval/scene.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/matcher.hpp"

using namespace videt;

namespace {
double bad1_all(const eval::Scene& scene, ThreadPool& pool) {
    const ImageU8 l = read_gray8(scene.left.string());
    const ImageU8 r = read_gray8(scene.right.string());
    stereo::StereoParams p;
    p.max_disparity = scene.max_disparity;
    stereo::StereoMatcher matcher(p, l.width(), l.height(), pool);
    stereo::StereoResult result;
    matcher.compute(l, r, result);
    const auto metrics = eval::evaluate_disparity(result.disparity, eval::load_ground_truth(scene));
    EXPECT_EQ(metrics.front().region, "all");
    return metrics.front().bad_percent[1];  // threshold 1 px
}
const std::string kRoot = std::string(VIDET_DATA_DIR) + "/stereo";
}  // namespace

TEST(MiddleburyRegression, ClassicScenesStayWithinOnePointOfTheRecordedFigures) {
    // Recorded with the default StereoParams (docs/stereo.md), identical on every SIMD level.
    const std::map<std::string, double> recorded{{"tsukuba", 7.89}, {"venus", 2.87}, {"teddy", 16.57}, {"cones", 11.60}};
    ThreadPool pool(2);
    for (const auto& [name, figure] : recorded) {
        const double bad = bad1_all(eval::read_scene(kRoot + "/" + name), pool);
        EXPECT_LE(bad, figure + 1.0) << name;
        EXPECT_GE(bad, figure - 1.0) << name << ": better than recorded — update the figure here and in docs/stereo.md";
    }
}

TEST(MiddleburyRegression, ThirteenSceneMeanMeetsTheTarget) {
    ThreadPool pool(2);
    const auto scenes = eval::list_scenes(kRoot);
    ASSERT_EQ(scenes.size(), 13u);
    double sum = 0;
    for (const auto& scene : scenes) sum += bad1_all(scene, pool);
    EXPECT_LE(sum / 13, 13.5);  // the target of docs/stereo.md (12.38 measured)
}
