#pragma once
// Scene benchmark: runs a disparity method on Middlebury scenes and scores what it produces
// (middlebury.hpp). The method is any callable, so the driver knows nothing of a particular matcher.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "videt/eval/middlebury.hpp"
#include "videt/eval/scene.hpp"
#include "videt/image.hpp"

namespace videt::eval {

// What a method produced for one pair.
struct MethodOutput {
    ImageF32 disparity;   // final map, px, left-referenced; +inf (or NaN) where it has no estimate
    ImageF32 semi_dense;  // optional (empty = none): the map before filling, +inf where rejected
    double time_ms = -1;  // the method's own timing of the pair; < 0: the driver times the whole call
};

// Computes the disparity of `scene` from its views, read as 8-bit gray. Both outputs must have
// the left view's size.
using DisparityMethod =
    std::function<MethodOutput(const Scene& scene, const ImageU8& left_gray, const ImageU8& right_gray)>;

struct SceneEvaluation {
    std::string scene;
    std::vector<RegionMetrics> dense;       // the final map, per region (all, nonocc, disc where present)
    std::vector<RegionMetrics> semi_dense;  // the semi-dense map per region; empty when the method gives none
    double time_ms = 0;                     // per pair
};

// A region's figures averaged over the scenes that have it: every percentage and error is the
// plain mean of the scenes' values (NaN values left out); pixel counts are summed.
struct MeanMetrics {
    RegionMetrics mean;
    int scene_count = 0;
};

struct BenchmarkResult {
    std::vector<SceneEvaluation> scenes;  // in the order given
    std::vector<MeanMetrics> mean_dense;       // per region, all / nonocc / disc order
    std::vector<MeanMetrics> mean_semi_dense;  // empty when no scene has a semi-dense map
    double mean_time_ms = 0;
};

// Reads the scene's views and ground truth, runs the method and scores its maps. Throws
// videt::Error on unreadable scene files and when an output's size is not the left view's.
SceneEvaluation evaluate_scene(const Scene& scene, const DisparityMethod& method);

// Per-region means over scenes (one list of RegionMetrics per scene; empty lists are skipped).
std::vector<MeanMetrics> mean_over_scenes(const std::vector<std::vector<RegionMetrics>>& per_scene);

// Called before each scene is run: index in [0, count).
using BenchmarkProgress = std::function<void(std::size_t index, std::size_t count, const Scene& scene)>;

// evaluate_scene on every scene, then the means.
BenchmarkResult run_benchmark(const std::vector<Scene>& scenes, const DisparityMethod& method,
                              const BenchmarkProgress& progress = {});

}  // namespace videt::eval
