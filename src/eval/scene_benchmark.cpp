#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>

#include "videt/error.hpp"
#include "videt/eval/benchmark.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/params.hpp"

namespace videt::eval {
namespace {

void check_output_size(const Scene& scene, const ImageU8& left, const ImageF32& map, const char* what) {
    if (map.width() != left.width() || map.height() != left.height() || map.channels() != 1)
        throw Error(scene.folder.string() + ": the method's " + what + " map is " + std::to_string(map.width()) +
                    "x" + std::to_string(map.height()) + " with " + std::to_string(map.channels()) +
                    " channel(s); expected 1 channel of the left view's size " + std::to_string(left.width()) +
                    "x" + std::to_string(left.height()));
}

// Running mean of one figure over scenes, skipping NaN.
struct MeanAccumulator {
    double sum = 0;
    int count = 0;
    void add(double value) {
        if (std::isnan(value)) return;
        sum += value;
        ++count;
    }
    double mean() const { return count > 0 ? sum / count : std::nan(""); }
};

}  // namespace

SceneEvaluation evaluate_scene(const Scene& scene, const DisparityMethod& method) {
    check_stereo_pair_files(scene.left.string(), scene.right.string(), stereo::kMaxStereoPixels);  // before decoding
    const GroundTruth gt = load_ground_truth(scene);
    const ImageU8 left = read_gray8(scene.left.string());
    const ImageU8 right = read_gray8(scene.right.string());
    if (!left.same_size(right))
        throw Error(scene.right.string() + ": size differs from the left view " + scene.left.string());

    const auto start = std::chrono::steady_clock::now();
    MethodOutput output = method(scene, left, right);
    const auto stop = std::chrono::steady_clock::now();

    check_output_size(scene, left, output.disparity, "disparity");
    SceneEvaluation evaluation;
    evaluation.scene = scene.name;
    evaluation.time_ms = output.time_ms >= 0 ? output.time_ms
                                             : std::chrono::duration<double, std::milli>(stop - start).count();
    evaluation.dense = evaluate_disparity(output.disparity, gt, scene.name + " disparity");
    if (!output.semi_dense.empty()) {
        check_output_size(scene, left, output.semi_dense, "semi-dense");
        evaluation.semi_dense = evaluate_disparity(output.semi_dense, gt, scene.name + " semi-dense disparity");
    }
    return evaluation;
}

std::vector<MeanMetrics> mean_over_scenes(const std::vector<std::vector<RegionMetrics>>& per_scene) {
    constexpr std::size_t kThresholds = kBadThresholdsPx.size();
    struct RegionSums {
        std::string region;
        int scene_count = 0;
        std::int64_t scored = 0, valid = 0;
        std::array<MeanAccumulator, kThresholds> bad, bad_valid;
        MeanAccumulator density, mae, rms;
    };
    std::vector<RegionSums> sums;
    for (const auto& scene : per_scene) {
        for (const RegionMetrics& m : scene) {
            auto it = std::find_if(sums.begin(), sums.end(), [&](const RegionSums& s) { return s.region == m.region; });
            if (it == sums.end()) {
                sums.push_back({});
                it = sums.end() - 1;
                it->region = m.region;
            }
            ++it->scene_count;
            it->scored += m.scored_pixels;
            it->valid += m.valid_pixels;
            for (std::size_t t = 0; t < kThresholds; ++t) {
                it->bad[t].add(m.bad_percent[t]);
                it->bad_valid[t].add(m.bad_valid_percent[t]);
            }
            it->density.add(m.density_percent);
            it->mae.add(m.mean_abs_error_px);
            it->rms.add(m.rms_error_px);
        }
    }
    std::vector<MeanMetrics> means;
    means.reserve(sums.size());
    for (const RegionSums& s : sums) {
        MeanMetrics m;
        m.scene_count = s.scene_count;
        m.mean.region = s.region;
        m.mean.scored_pixels = s.scored;
        m.mean.valid_pixels = s.valid;
        for (std::size_t t = 0; t < kThresholds; ++t) {
            m.mean.bad_percent[t] = s.bad[t].mean();
            m.mean.bad_valid_percent[t] = s.bad_valid[t].mean();
        }
        m.mean.density_percent = s.density.mean();
        m.mean.mean_abs_error_px = s.mae.mean();
        m.mean.rms_error_px = s.rms.mean();
        means.push_back(std::move(m));
    }
    return means;
}

BenchmarkResult run_benchmark(const std::vector<Scene>& scenes, const DisparityMethod& method,
                              const BenchmarkProgress& progress) {
    BenchmarkResult result;
    result.scenes.reserve(scenes.size());
    std::vector<std::vector<RegionMetrics>> dense, semi_dense;
    MeanAccumulator time;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        if (progress) progress(i, scenes.size(), scenes[i]);
        SceneEvaluation evaluation = evaluate_scene(scenes[i], method);
        dense.push_back(evaluation.dense);
        semi_dense.push_back(evaluation.semi_dense);
        time.add(evaluation.time_ms);
        result.scenes.push_back(std::move(evaluation));
    }
    result.mean_dense = mean_over_scenes(dense);
    result.mean_semi_dense = mean_over_scenes(semi_dense);
    result.mean_time_ms = time.mean();
    return result;
}

}  // namespace videt::eval
