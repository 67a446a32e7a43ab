// `videt stereo`: the Videt Stereo Algorithm on one rectified pair.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <utility>

#include "cli_util.hpp"
#include "commands.hpp"
#include "image/output_set.hpp"
#include "stereo_options.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/calibration/rectify.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/relief/export.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/stereo/preview.hpp"

namespace videt::cli {
namespace {

struct StereoOptions {
    std::string left, right, output, semi_dense, preview, preview_color, reasons, relief;
    std::string calibration, depth;  // a raw pair rectified first; its metric depth (mm)
    stereo::StereoParams params;
    double nearest_mm = 0.0;             // with --calibration: sets params.max_disparity (0: not given)
    bool max_disparity_given = false;    // --max-disparity on the command line
    int threads = 0;
    int repeat = 1;
    bool json = false;
};

double density(const ImageF32& d) {
    std::size_t valid = 0;
    for (std::size_t i = 0; i < d.size(); ++i) valid += std::isfinite(d.data()[i]);
    return d.size() ? double(valid) / double(d.size()) : 0.0;
}

// Every file the command reads and writes, checked before any work (image/output_set.hpp).
void declare_files(const StereoOptions& o, OutputSet& files) {
    files.input(o.left, "LEFT");
    files.input(o.right, "RIGHT");
    files.output(o.output, "-o");
    if (!o.calibration.empty()) files.input(o.calibration, "--calibration");
    if (!o.depth.empty()) {  // the PFM and its tag (PFM.json), which says it is depth in mm
        files.output(o.depth, "--depth");
        files.output(depth_tag_path(o.depth), "--depth");
    }
    const std::pair<const std::string&, const char*> optional[] = {
        {o.semi_dense, "--semi-dense"}, {o.preview, "--preview"}, {o.preview_color, "--preview-color"}, {o.reasons, "--reasons"}};
    for (const auto& [path, option] : optional)
        if (!path.empty()) files.output(path, option);
    if (!o.relief.empty())  // a bad extension fails here; the left image is the texture
        for (const std::string& file : relief::relief_files(o.relief, true)) files.output(file, "--relief");
}

void write_outputs(const StereoOptions& o, const stereo::StereoParams& params, const stereo::StereoResult& result,
                   const ImageU8& left_image, const calibration::StereoCalibration* calib, OutputSet& files) {
    const auto lo = static_cast<float>(params.min_disparity);
    const auto hi = static_cast<float>(params.max_disparity);
    write_pfm(files.stage(o.output), result.disparity);
    if (!o.depth.empty()) {
        ImageF32 depth_mm;
        calibration::depth_from_disparity(result.disparity, *calib, depth_mm);
        write_depth_pfm(files.stage(o.depth), depth_mm);  // its tag lands beside it, staged too
    }
    if (!o.semi_dense.empty()) write_pfm(files.stage(o.semi_dense), result.semi_dense);
    if (!o.preview.empty()) write_png(files.stage(o.preview), stereo::disparity_preview(result.disparity, lo, hi));
    if (!o.preview_color.empty())
        write_png(files.stage(o.preview_color), stereo::disparity_preview_color(result.disparity, lo, hi));
    if (!o.reasons.empty())
        write_png(files.stage(o.reasons), stereo::rejection_preview(result.semi_dense, result.rejection, lo, hi));
    if (!o.relief.empty())  // the relief defaults (160 mm wide, 30 mm high), the left image as texture
        relief::write_relief(files.stage(o.relief), relief::ReliefModel::build(result.disparity, relief::ReliefParams{}),
                             left_image);
    files.commit();
}

int run_stereo(const StereoOptions& o) {
    if (o.repeat < 1) throw Error("--repeat: must be at least 1");
    if (o.threads < 0) throw Error("--threads: must be >= 0 (0 = all cores)");
    if (!o.depth.empty() && o.calibration.empty()) throw Error("--depth: needs --calibration (the focal length and baseline)");
    check_nearest_option(o.nearest_mm, o.calibration, o.max_disparity_given);
    OutputSet files;
    declare_files(o, files);
    // Sizes from the headers first: a mismatch or a view too large fails before anything is decoded.
    const ImageInfo info = check_stereo_pair_files(o.left, o.right, stereo::kMaxStereoPixels);
    std::unique_ptr<calibration::StereoCalibration> calib;
    stereo::StereoParams params = o.params;
    if (!o.calibration.empty()) {
        calib = std::make_unique<calibration::StereoCalibration>(calibration::read_calibration(o.calibration));
        calibration::check_image_size(*calib, info.width, info.height, o.calibration);
        if (o.nearest_mm != 0.0) params.max_disparity = max_disparity_for_nearest(*calib, o.nearest_mm, params, info.width);
    }
    params.validate(info.width, info.height);
    if (!o.relief.empty() && std::int64_t{info.width} * info.height > relief::kMaxReliefGridPoints)
        throw Error("--relief: a " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                    " map is more than a relief's " + std::to_string(relief::kMaxReliefGridPoints) +
                    " grid points (make it with videt relief --step)");
    ImageU8 left_image = read_image8(o.left);  // kept in colour as the relief's texture
    ImageU8 left = to_gray(left_image);
    ImageU8 right = read_gray8(o.right);
    if (calib) {  // a raw pair: gray, then undistorted and rectified, as `videt run` does
        const calibration::StereoRectifier rectifier(*calib, o.calibration);
        const ImageU8 raw_left = std::move(left), raw_right = std::move(right), raw_texture = std::move(left_image);
        rectifier.rectify(raw_left, raw_right, left, right);
        rectifier.left_table().apply(raw_texture, left_image, o.calibration);
    }
    if (!left.same_size(right)) throw Error(o.right + ": size differs from the left image " + o.left);
    ThreadPool pool(o.threads);
    stereo::StereoMatcher matcher(params, left.width(), left.height(), pool);
    stereo::StereoResult result;
    std::vector<double> total_ms;
    std::array<std::vector<double>, static_cast<int>(stereo::Stage::count)> stage_ms;
    Progress progress("stereo: matching");
    for (int i = 0; i < o.repeat; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        matcher.compute(left, right, result);
        total_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        for (int s = 0; s < static_cast<int>(stereo::Stage::count); ++s) stage_ms[s].push_back(result.stage_ms[s]);
        if (o.repeat > 1) progress.update(i + 1, o.repeat);
    }
    progress.finish();

    write_outputs(o, params, result, left_image, calib.get(), files);

    const double median_ms = median_of(total_ms);
    if (o.json) {
        nlohmann::json j;
        j["width"] = left.width();
        j["height"] = left.height();
        j["min_disparity"] = params.min_disparity;
        j["max_disparity"] = params.max_disparity;
        j["window"] = params.window;
        j["threads"] = pool.size();
        j["repeat"] = o.repeat;
        j["compute_ms_median"] = median_ms;
        j["compute_ms_min"] = *std::min_element(total_ms.begin(), total_ms.end());
        nlohmann::json stages;
        for (int s = 0; s < static_cast<int>(stereo::Stage::count); ++s)
            stages[stereo::stage_name(static_cast<stereo::Stage>(s))] = median_of(stage_ms[s]);
        j["stage_ms"] = stages;
        j["density_semi_dense"] = density(result.semi_dense);
        j["density"] = density(result.disparity);
        j["matched_pixels"] = result.matched_pixels;
        j["at_last_disparity_pixels"] = result.at_last_disparity_pixels;
        j["at_last_disparity_share"] = result.at_last_disparity_share();
        if (calib) {
            j["focal_baseline_px_mm"] = calib->focal_baseline_px_mm();
            j["nearest_depth_mm"] = calib->depth_at_disparity_mm(params.max_disparity);
        }
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("%dx%d, disparities %d..%d, %d thread(s): %.2f ms median over %d run(s); density %.1f%% semi-dense, %.1f%% final\n",
                    left.width(), left.height(), params.min_disparity, params.max_disparity, pool.size(), median_ms,
                    o.repeat, 100 * density(result.semi_dense), 100 * density(result.disparity));
    }
    if (result.saturated())
        warn_saturated("videt stereo", result.at_last_disparity_share(), params.max_disparity, calib.get());
    return 0;
}

}  // namespace

void add_stereo_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<StereoOptions>();
    CLI::App* cmd = app.add_subcommand("stereo", "Dense disparity from a rectified pair, or a raw one with --calibration (Videt Stereo Algorithm)");
    cmd->add_option("LEFT", o->left, "Left image (gray or RGB PNG, JPEG, PGM/PPM)")->required();
    cmd->add_option("RIGHT", o->right, "Right image, same size")->required();
    cmd->add_option("-o,--output", o->output, "Final dense disparity, PFM (px, +inf = invalid)")->required();
    cmd->add_option("--semi-dense", o->semi_dense, "Semi-dense map after validation and sub-pixel, PFM");
    cmd->add_option("--preview", o->preview, "Disparity picture, PNG (255 gray levels, brighter = closer, 0 = invalid)");
    cmd->add_option("--preview-color", o->preview_color, "Colour-mapped disparity picture, PNG");
    cmd->add_option("--reasons", o->reasons, "Semi-dense map with rejected pixels coloured by reason, PNG");
    cmd->add_option("--relief", o->relief, "Bas-relief model of the final map: .wrl, .glb, .ply, .obj or .stl");
    cmd->add_option("--calibration", o->calibration,
                    "CALIB.json (videt calibrate): LEFT and RIGHT are raw views, rectified before matching");
    cmd->add_option("--depth", o->depth,
                    "With --calibration: depth Z = f*B/d, PFM (mm, +inf = unknown), and beside it its tag as a depth "
                    "map (the name + .json)");
    add_stereo_params(*cmd, o->params);
    add_nearest_option(*cmd, o->nearest_mm);
    cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
    cmd->add_option("--repeat", o->repeat, "Match the loaded pair N times (timing)")->capture_default_str();
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
    cmd->callback([o, cmd, &action] {
        o->max_disparity_given = cmd->count("--max-disparity") > 0;
        action = [o] { return run_stereo(*o); };
    });
}

}  // namespace videt::cli
