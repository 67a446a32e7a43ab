// The scene benchmark driver, run with trivial methods of known outcome on the bundled scenes.
#include "videt/eval/benchmark.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "videt/error.hpp"

namespace {

using videt::ImageF32;
using videt::ImageU8;
using videt::eval::MethodOutput;
using videt::eval::RegionMetrics;
using videt::eval::Scene;

constexpr float kInf = std::numeric_limits<float>::infinity();
const std::string kStereoDir = std::string(VIDET_DATA_DIR) + "/stereo";

MethodOutput ground_truth_method(const Scene& scene, const ImageU8&, const ImageU8&) {
    MethodOutput out;
    out.disparity = videt::eval::load_ground_truth(scene).disparity;
    return out;
}

TEST(SceneBenchmark, GroundTruthAsTheMethodScoresPerfectly) {
    const auto scenes = videt::eval::list_scenes(kStereoDir);
    std::vector<std::size_t> progress_seen;
    const auto result = videt::eval::run_benchmark(scenes, ground_truth_method,
                                                   [&](std::size_t index, std::size_t count, const Scene& scene) {
                                                       EXPECT_EQ(count, scenes.size());
                                                       EXPECT_EQ(scene.name, scenes[index].name);
                                                       progress_seen.push_back(index);
                                                   });
    ASSERT_EQ(result.scenes.size(), 13u);
    EXPECT_EQ(progress_seen, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const auto& s = result.scenes[i];
        EXPECT_EQ(s.scene, scenes[i].name);
        EXPECT_EQ(s.dense.size(), scenes[i].masks.empty() ? 1u : 3u);
        EXPECT_TRUE(s.semi_dense.empty());
        EXPECT_GE(s.time_ms, 0.0);
        for (const RegionMetrics& m : s.dense) {
            for (double bad : m.bad_percent) EXPECT_EQ(bad, 0.0);
            EXPECT_EQ(m.density_percent, 100.0);
        }
    }
    ASSERT_EQ(result.mean_dense.size(), 3u);
    EXPECT_EQ(result.mean_dense[0].mean.region, "all");
    EXPECT_EQ(result.mean_dense[0].scene_count, 13);
    EXPECT_EQ(result.mean_dense[1].mean.region, "nonocc");
    EXPECT_EQ(result.mean_dense[1].scene_count, 4);  // tsukuba, venus, teddy, cones
    EXPECT_EQ(result.mean_dense[2].mean.region, "disc");
    EXPECT_EQ(result.mean_dense[2].scene_count, 4);
    for (const auto& mean : result.mean_dense) {
        for (double bad : mean.mean.bad_percent) EXPECT_EQ(bad, 0.0);
        EXPECT_EQ(mean.mean.density_percent, 100.0);
        EXPECT_EQ(mean.mean.mean_abs_error_px, 0.0);
    }
    EXPECT_TRUE(result.mean_semi_dense.empty());
}

TEST(SceneBenchmark, AllInvalidMethodScoresAllBadAndSemiDenseIsScoredToo) {
    std::vector<Scene> scenes{videt::eval::read_scene(kStereoDir + "/cones"),
                              videt::eval::read_scene(kStereoDir + "/art")};
    const auto method = [](const Scene& scene, const ImageU8& left, const ImageU8& right) {
        EXPECT_EQ(left.channels(), 1);  // views arrive as 8-bit gray of one size
        EXPECT_TRUE(left.same_size(right));
        MethodOutput out;
        out.disparity = ImageF32(left.width(), left.height(), 1, kInf);
        // Semi-dense: the GT where x is even, none elsewhere.
        out.semi_dense = videt::eval::load_ground_truth(scene).disparity;
        for (int y = 0; y < left.height(); ++y)
            for (int x = 1; x < left.width(); x += 2) out.semi_dense(x, y) = kInf;
        out.time_ms = 12.5;
        return out;
    };
    const auto result = videt::eval::run_benchmark(scenes, method);
    ASSERT_EQ(result.scenes.size(), 2u);
    for (const auto& s : result.scenes) {
        EXPECT_EQ(s.time_ms, 12.5);  // the method's own timing is kept
        for (const RegionMetrics& m : s.dense) {
            for (double bad : m.bad_percent) EXPECT_EQ(bad, 100.0);
            EXPECT_EQ(m.density_percent, 0.0);
            EXPECT_TRUE(std::isnan(m.mean_abs_error_px));
        }
        ASSERT_EQ(s.semi_dense.size(), s.dense.size());
        for (const RegionMetrics& m : s.semi_dense) {
            EXPECT_GT(m.density_percent, 40.0);
            EXPECT_LT(m.density_percent, 60.0);
            for (double bad : m.bad_valid_percent) EXPECT_EQ(bad, 0.0);
            EXPECT_DOUBLE_EQ(m.bad_percent[1], 100.0 - m.density_percent);
        }
    }
    EXPECT_EQ(result.mean_time_ms, 12.5);
    ASSERT_EQ(result.mean_dense.size(), 3u);
    EXPECT_EQ(result.mean_dense[0].scene_count, 2);
    EXPECT_EQ(result.mean_dense[1].scene_count, 1);
    EXPECT_EQ(result.mean_dense[0].mean.bad_percent[1], 100.0);
    EXPECT_TRUE(std::isnan(result.mean_dense[0].mean.mean_abs_error_px));  // no scene has a valid pixel
    ASSERT_EQ(result.mean_semi_dense.size(), 3u);
    EXPECT_DOUBLE_EQ(result.mean_semi_dense[0].mean.density_percent,
                     (result.scenes[0].semi_dense[0].density_percent + result.scenes[1].semi_dense[0].density_percent) / 2);
}

TEST(SceneBenchmark, OutputOfTheWrongSizeThrowsNamingTheScene) {
    const Scene scene = videt::eval::read_scene(kStereoDir + "/tsukuba");
    const auto small = [](const Scene&, const ImageU8& left, const ImageU8&) {
        MethodOutput out;
        out.disparity = ImageF32(left.width() - 1, left.height(), 1, 1.0f);
        return out;
    };
    try {
        videt::eval::evaluate_scene(scene, small);
        ADD_FAILURE() << "expected videt::Error";
    } catch (const videt::Error& e) {
        EXPECT_NE(std::string(e.what()).find("tsukuba"), std::string::npos) << e.what();
    }
    const auto bad_semi = [](const Scene&, const ImageU8& left, const ImageU8&) {
        MethodOutput out;
        out.disparity = ImageF32(left.width(), left.height(), 1, 1.0f);
        out.semi_dense = ImageF32(left.width(), left.height(), 3, 1.0f);
        return out;
    };
    EXPECT_THROW(videt::eval::evaluate_scene(scene, bad_semi), videt::Error);
}

TEST(SceneBenchmark, MeanSkipsMissingRegionsAndNaN) {
    RegionMetrics a_all, a_non, b_all;
    a_all.region = "all";
    a_all.scored_pixels = 100;
    a_all.valid_pixels = 50;
    a_all.bad_percent = {60, 50, 40, 30};
    a_all.density_percent = 50;
    a_all.mean_abs_error_px = 2;
    a_all.rms_error_px = 3;
    a_non = a_all;
    a_non.region = "nonocc";
    b_all.region = "all";
    b_all.scored_pixels = 300;
    b_all.valid_pixels = 0;
    b_all.bad_percent = {100, 100, 100, 100};
    b_all.density_percent = 0;
    b_all.mean_abs_error_px = std::nan("");
    b_all.rms_error_px = std::nan("");
    const auto means = videt::eval::mean_over_scenes({{a_all, a_non}, {}, {b_all}});
    ASSERT_EQ(means.size(), 2u);
    EXPECT_EQ(means[0].mean.region, "all");
    EXPECT_EQ(means[0].scene_count, 2);
    EXPECT_EQ(means[0].mean.scored_pixels, 400);
    EXPECT_EQ(means[0].mean.valid_pixels, 50);
    EXPECT_DOUBLE_EQ(means[0].mean.bad_percent[1], 75.0);
    EXPECT_DOUBLE_EQ(means[0].mean.density_percent, 25.0);
    EXPECT_DOUBLE_EQ(means[0].mean.mean_abs_error_px, 2.0);  // b has none: left out
    EXPECT_EQ(means[1].mean.region, "nonocc");
    EXPECT_EQ(means[1].scene_count, 1);
    EXPECT_DOUBLE_EQ(means[1].mean.bad_percent[0], 60.0);
}

}  // namespace
