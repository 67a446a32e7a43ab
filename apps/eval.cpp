// `videt eval`: Middlebury scores of one disparity map, or of the VSA matcher over scene folders.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "eval_report.hpp"
#include "stereo_options.hpp"
#include "videt/error.hpp"
#include "videt/eval/benchmark.hpp"
#include "videt/eval/middlebury.hpp"
#include "videt/eval/scene.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/thread_pool.hpp"

namespace videt::cli {
namespace {

struct EvalOptions {
    std::string disparity, ground_truth, masks;
    double gt_scale = 0;
    std::string scenes;
    stereo::StereoParams params;
    int threads = 0;
    int repeat = 1;
    bool json = false;
};

int run_eval_file(const EvalOptions& o) {
    if (!(o.gt_scale > 0)) throw Error("--disparity-scale: must be a number > 0");
    const eval::GroundTruth gt = eval::load_ground_truth(o.ground_truth, o.gt_scale, o.masks);
    check_not_depth_map(o.disparity);  // a depth map (videt stereo --depth) is no estimate of disparity
    const ImageF32 estimate = read_pfm(o.disparity);
    const auto metrics = eval::evaluate_disparity(estimate, gt, o.disparity);
    if (o.json) {
        const nlohmann::json j{{"disparity", o.disparity},
                               {"ground_truth", o.ground_truth},
                               {"gt_scale", o.gt_scale},
                               {"masks", o.masks.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.masks)},
                               {"regions", regions_json(metrics)}};
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("%s against %s (gt_scale %g)\n%s", o.disparity.c_str(), o.ground_truth.c_str(), o.gt_scale,
                    metrics_table(metrics).c_str());
    }
    return 0;
}

int run_eval_scenes(const EvalOptions& o) {
    if (o.repeat < 1) throw Error("--repeat: must be at least 1");
    if (o.threads < 0) throw Error("--threads: must be >= 0 (0 = all cores)");
    const std::vector<eval::Scene> scenes = eval::list_scenes(o.scenes);
    ThreadPool pool(o.threads);

    // The VSA with the given settings and the scene's search range; timed over `repeat` runs.
    const eval::DisparityMethod vsa = [&](const eval::Scene& scene, const ImageU8& left, const ImageU8& right) {
        stereo::StereoParams params = o.params;
        params.max_disparity = scene.max_disparity;
        try {  // the range comes from scene.json, not from a flag
            params.validate(left.width(), left.height());
        } catch (const ParameterError& e) {
            if (e.parameter() != "StereoParams::max_disparity") throw;
            throw Error((scene.folder / "scene.json").string() + ": max_disparity: " + e.problem());
        }
        stereo::StereoMatcher matcher(params, left.width(), left.height(), pool);
        stereo::StereoResult result;
        std::vector<double> times_ms;
        for (int i = 0; i < o.repeat; ++i) {
            const auto start = std::chrono::steady_clock::now();
            matcher.compute(left, right, result);
            times_ms.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        eval::MethodOutput out;
        out.disparity = std::move(result.disparity);
        out.semi_dense = std::move(result.semi_dense);
        out.time_ms = median_of(times_ms);
        return out;
    };

    Progress progress("eval:");
    const eval::BenchmarkResult result =
        eval::run_benchmark(scenes, vsa, [&](std::size_t index, std::size_t count, const eval::Scene& scene) {
            progress.update(static_cast<int>(index + 1), static_cast<int>(count), scene.name);
        });
    progress.finish();

    const stereo::StereoParams& p = o.params;
    const nlohmann::json settings{{"min_disparity", p.min_disparity},
                                  {"max_disparity", "scene.json max_disparity"},
                                  {"window", p.window},
                                  {"norm_window", p.norm_window},
                                  {"cost_truncation", p.cost_truncation},
                                  {"left_right_check", p.left_right_check},
                                  {"left_right_tolerance_px", p.left_right_tolerance_px},
                                  {"texture_check", p.texture_check},
                                  {"texture_min_variance", p.texture_min_variance},
                                  {"uniqueness_check", p.uniqueness_check},
                                  {"subpixel", p.subpixel},
                                  {"median_window", p.median_window},
                                  {"fill", p.fill},
                                  {"fill_max_gradient", p.fill_max_gradient},
                                  {"threads", pool.size()},
                                  {"repeat", o.repeat},
                                  {"time", "median compute() wall time per pair, ms"}};
    if (o.json) {
        std::cout << benchmark_json("VSA", settings, result).dump(2) << "\n";
    } else {
        std::printf("VSA, window %d, %d thread(s), time = median of %d run(s)\n\n", p.window, pool.size(), o.repeat);
        for (const auto& scene : result.scenes) std::printf("%s\n", scene_table(scene).c_str());
        std::printf("%s", mean_table(result).c_str());
    }
    return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<EvalOptions>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Middlebury scores (bad pixels, density, MAE, RMS) of a disparity map, or of the VSA on scene folders");
    CLI::Option* disparity = cmd->add_option("DISP", o->disparity, "Estimated disparity, PFM (px, +inf = none)");
    CLI::Option* gt = cmd->add_option("GT", o->ground_truth, "Ground truth, 8-bit gray PNG/PGM (value / disparity-scale px, 0 = unknown)");
    CLI::Option* gt_scale = cmd->add_option("--disparity-scale,--gt-scale", o->gt_scale,
                                                  "Ground-truth values per pixel of disparity (--gt-scale is an alias)");
    CLI::Option* masks = cmd->add_option("--masks", o->masks, "Folder with all.png / nonocc.png / disc.png (255 = scored)");
    CLI::Option* scenes = cmd->add_option("--scenes", o->scenes,
                                          "Run the VSA on every scene folder under DIR (scene.json, left/right/gt.png)");
    scenes->excludes(disparity)->excludes(gt)->excludes(gt_scale)->excludes(masks);
    const std::size_t before_matcher_options = cmd->get_options().size();
    add_stereo_params(*cmd, o->params, /*with_range=*/false);
    cmd->add_option("--threads", o->threads, "Matcher threads (0 = all cores)")->capture_default_str();
    cmd->add_option("--repeat", o->repeat, "Match each pair N times; the time is the median")->capture_default_str();
    std::vector<CLI::Option*> matcher_options;
    const auto all_options = cmd->get_options();
    for (std::size_t i = before_matcher_options; i < all_options.size(); ++i) matcher_options.push_back(all_options[i]);
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout");

    cmd->callback([o, &action, disparity, gt, gt_scale, scenes, matcher_options] {
        if (scenes->count() > 0) {
            action = [o] { return run_eval_scenes(*o); };
            return;
        }
        if (disparity->count() == 0 || gt->count() == 0)
            throw CLI::ValidationError("eval", "give DISP.pfm GT.png --disparity-scale S, or --scenes DIR");
        if (gt_scale->count() == 0) throw CLI::ValidationError("--disparity-scale", "required with DISP.pfm GT.png");
        for (const CLI::Option* option : matcher_options)
            if (option->count() > 0) throw CLI::ValidationError(option->get_name(), "only applies with --scenes");
        action = [o] { return run_eval_file(*o); };
    });
}

}  // namespace videt::cli
