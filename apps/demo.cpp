// `videt demo`: the built-in default job. Runs the Videt Stereo Algorithm on the bundled
// Middlebury teddy pair, writes the disparity map and its pictures, and prints its score
// against the ground truth — no camera, no download.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "eval_report.hpp"
#include "videt/error.hpp"
#include "videt/eval/scene.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/stereo/preview.hpp"

namespace videt::cli {
namespace {

struct DemoOptions {
    std::string out = "videt-demo";
    std::string scene = std::string(VIDET_DATA_DIR) + "/stereo/teddy";
    int threads = 0;
};

int run_demo(const DemoOptions& o) {
    namespace fs = std::filesystem;
    const eval::Scene scene = eval::read_scene(o.scene);
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) throw Error(o.out + ": cannot create the output folder: " + ec.message());
    const ImageU8 left = read_gray8(scene.left.string());
    const ImageU8 right = read_gray8(scene.right.string());
    stereo::StereoParams params;
    params.max_disparity = scene.max_disparity;
    ThreadPool pool(o.threads);
    stereo::StereoMatcher matcher(params, left.width(), left.height(), pool);
    stereo::StereoResult result;
    const auto t0 = std::chrono::steady_clock::now();
    matcher.compute(left, right, result);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    const fs::path dir(o.out);
    const float lo = 0, hi = static_cast<float>(params.max_disparity);
    write_pfm((dir / "disparity.pfm").string(), result.disparity);
    write_pfm((dir / "semi_dense.pfm").string(), result.semi_dense);
    write_png((dir / "disparity.png").string(), stereo::disparity_preview(result.disparity, lo, hi));
    write_png((dir / "disparity_color.png").string(), stereo::disparity_preview_color(result.disparity, lo, hi));
    write_png((dir / "rejections.png").string(), stereo::rejection_preview(result.semi_dense, result.rejection, lo, hi));
    const eval::GroundTruth gt = eval::load_ground_truth(scene);
    write_png((dir / "errors.png").string(), stereo::error_preview(result.disparity, gt.disparity));

    std::printf("videt demo: VSA on %s (%dx%d, disparities 0..%d), %d thread(s), %.1f ms\n", scene.name.c_str(),
                left.width(), left.height(), params.max_disparity, pool.size(), ms);
    std::printf("dense map against the Middlebury ground truth (bad = |d - gt| > threshold, holes count as bad):\n%s",
                metrics_table(eval::evaluate_disparity(result.disparity, gt)).c_str());
    std::printf("semi-dense map (after validation and sub-pixel):\n%s",
                metrics_table(eval::evaluate_disparity(result.semi_dense, gt)).c_str());
    std::printf("wrote %s: disparity.pfm, semi_dense.pfm, disparity.png, disparity_color.png, rejections.png, errors.png\n",
                o.out.c_str());
    return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<DemoOptions>();
    CLI::App* cmd = app.add_subcommand("demo", "The built-in default job: VSA on the bundled teddy pair, scored");
    cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
    cmd->add_option("--scene", o->scene, "Scene folder (left.png, right.png, gt.png, scene.json)")->capture_default_str();
    cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
    cmd->callback([o, &action] { action = [o] { return run_demo(*o); }; });
}

}  // namespace videt::cli
