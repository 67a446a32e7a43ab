// `videt relief`: disparity map → bas-relief model file (.wrl .glb .ply .obj .stl) and/or a
// rendered preview picture.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "image/output_set.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/export.hpp"
#include "videt/relief/relief_input.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/relief/render.hpp"

namespace videt::cli {
namespace {

struct ReliefOptions {
    std::string disparity_path;
    std::string output_path;
    std::string texture_path;
    std::string render_path;
    std::string render_size = "800x600";
    std::vector<double> view;  // yaw, pitch in degrees
    std::string map = "linear";
    std::string invalid = "fill";
    std::vector<double> disparity_range;
    double disparity_scale = 0.0;
    double depth_scale = 0.0;     // N of 1:N
    std::string calibration;      // f·B from CALIB.json
    relief::ReliefParams params;
    relief::ExportOptions export_options;
    bool json = false;
};

void parse_render_size(const std::string& text, relief::RenderOptions& render) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        throw Error("--render-size: expected WIDTHxHEIGHT in px, e.g. 800x600 (got '" + text + "')");
    render.width_px = w;
    render.height_px = h;
}

nlohmann::json bbox_json(const relief::Bounds& b) {
    return {{"min", {b.min_mm.x(), b.min_mm.y(), b.min_mm.z()}}, {"max", {b.max_mm.x(), b.max_mm.y(), b.max_mm.z()}}};
}

// Every file the command reads and writes, checked before any work (image/output_set.hpp).
void declare_files(const ReliefOptions& o, OutputSet& files) {
    files.input(o.disparity_path, "DISPARITY");
    if (!o.texture_path.empty()) files.input(o.texture_path, "--texture");
    if (!o.calibration.empty()) files.input(o.calibration, "--calibration");
    if (!o.output_path.empty())  // a bad extension fails here
        for (const std::string& file : relief::relief_files(o.output_path, !o.texture_path.empty()))
            files.output(file, "-o");
    if (!o.render_path.empty()) files.output(o.render_path, "--render");
}

int run_relief(ReliefOptions& o) {
    if (o.output_path.empty() && o.render_path.empty())
        throw Error("relief: nothing to write: give -o OUT.{wrl,glb,ply,obj,stl} and/or --render VIEW.png");
    OutputSet files;
    declare_files(o, files);
    relief::ReliefParams& params = o.params;
    params.mapping.kind = relief::parse_height_map_kind(o.map, "--map");
    if (o.invalid == "fill") params.invalid = relief::InvalidSamples::fill_background;
    else if (o.invalid == "drop") params.invalid = relief::InvalidSamples::drop_cells;
    else throw Error("--invalid: expected fill or drop (got '" + o.invalid + "')");
    if (!o.disparity_range.empty()) {
        params.mapping.fixed_range = true;
        params.mapping.disparity_min_px = o.disparity_range[0];
        params.mapping.disparity_max_px = o.disparity_range[1];
    }
    if (!o.calibration.empty()) {
        if (params.mapping.focal_baseline_px_mm > 0.0) throw Error("--focal-baseline: not with --calibration (which gives f*B)");
        params.mapping.focal_baseline_px_mm = calibration::read_calibration(o.calibration).focal_baseline_px_mm();
    }
    if (o.depth_scale != 0.0) {
        if (!(o.depth_scale >= 1.0) || !std::isfinite(o.depth_scale)) throw Error("--depth-scale: N of 1:N, at least 1");
        params.mapping.depth_scale = 1.0 / o.depth_scale;
    }
    params.validate();
    if (!(o.export_options.base_mm > 0.0) || !std::isfinite(o.export_options.base_mm))
        throw Error("--base-mm: must be a positive thickness in mm");
    relief::RenderOptions render;
    parse_render_size(o.render_size, render);
    if (!o.view.empty()) render.yaw_deg = o.view[0], render.pitch_deg = o.view[1];
    render.validate();

    const ImageF32 disparity = read_disparity(o.disparity_path, o.disparity_scale);
    ImageU8 texture;
    if (!o.texture_path.empty()) {
        texture = read_image8(o.texture_path);
        if (texture.width() != disparity.width() || texture.height() != disparity.height())
            throw Error("--texture " + o.texture_path + ": " + std::to_string(texture.width()) + "x" +
                        std::to_string(texture.height()) + " does not match the disparity map (" +
                        std::to_string(disparity.width()) + "x" + std::to_string(disparity.height()) + ")");
    }
    const relief::ReliefModel model = relief::build_from_disparity(disparity, params, o.disparity_path);
    if (model.empty()) throw Error(o.disparity_path + ": no valid disparity left to model");

    const relief::ReliefStats& stats = model.stats();
    nlohmann::json report = {{"input", o.disparity_path}};
    relief::ExportSummary summary;
    summary.vertices = stats.vertices;
    summary.triangles = stats.triangles;
    summary.bounds = model.bounds();
    if (!o.output_path.empty()) {
        summary = relief::write_relief(files.stage(o.output_path), model, texture, o.export_options);
        report["output"] = o.output_path;
        report["format"] = relief::to_string(summary.format);
        nlohmann::json written = nlohmann::json::array();  // under their final names, beside the model
        for (const std::string& file : summary.files)
            written.push_back((std::filesystem::path(o.output_path).parent_path() / std::filesystem::path(file).filename()).string());
        report["files"] = written;
    }
    if (!o.render_path.empty()) {
        write_png(files.stage(o.render_path), relief::render_relief(model, texture, render));
        report["render"] = o.render_path;
    }
    files.commit();
    const relief::HeightCurve& curve = model.height_curve();
    report["vertices"] = summary.vertices;
    report["triangles"] = summary.triangles;
    report["bbox_mm"] = bbox_json(summary.bounds);
    report["surface"] = {{"vertices", stats.vertices}, {"triangles", stats.triangles}, {"bbox_mm", bbox_json(model.bounds())}};
    report["grid"] = {{"columns", stats.columns}, {"rows", stats.rows}, {"step_px", model.step_px()},
                      {"spacing_mm", model.spacing_mm()}};
    report["samples"] = {{"total", stats.samples}, {"invalid", stats.invalid_samples},
                         {"filled", stats.filled_samples}, {"dropped_cells", stats.dropped_cells}};
    report["mapping"] = {{"kind", relief::to_string(curve.kind())},
                         {"disparity_range_px", {curve.disparity_min_px(), curve.disparity_max_px()}},
                         {"height_mm", curve.height_range_mm()}};
    if (curve.kind() == relief::HeightMapKind::compressed) report["mapping"]["compression"] = curve.compression();
    const double fb = params.mapping.focal_baseline_px_mm;
    if (fb > 0.0 && curve.disparity_max_px() > 0.0)
        report["mapping"]["depth_range_mm"] = {fb / curve.disparity_max_px(),
                                               curve.disparity_min_px() > 0.0 ? fb / curve.disparity_min_px() : INFINITY};
    if (o.json) {
        std::printf("%s\n", report.dump(2).c_str());
    } else {
        const auto& b = summary.bounds;
        std::printf("videt relief: %s: %lld vertices, %lld triangles, bbox %.2f..%.2f x %.2f..%.2f x %.2f..%.2f mm; "
                    "%lld of %lld samples invalid (%lld filled, %lld cells dropped)\n",
                    o.output_path.empty() ? o.render_path.c_str() : o.output_path.c_str(),
                    static_cast<long long>(summary.vertices), static_cast<long long>(summary.triangles), b.min_mm.x(),
                    b.max_mm.x(), b.min_mm.y(), b.max_mm.y(), b.min_mm.z(), b.max_mm.z(),
                    static_cast<long long>(stats.invalid_samples), static_cast<long long>(stats.samples),
                    static_cast<long long>(stats.filled_samples), static_cast<long long>(stats.dropped_cells));
    }
    return 0;
}

}  // namespace

void add_relief_command(CLI::App& app, Action& action) {
    auto options = std::make_shared<ReliefOptions>();
    CLI::App* cmd = app.add_subcommand("relief", "Build the bas-relief model of a disparity map and export or render it");
    cmd->add_option("disparity", options->disparity_path, "Disparity map: PFM (+inf = invalid), or PNG/PNM with --disparity-scale")
        ->required();
    cmd->add_option("-o,--output", options->output_path, "Model file: .wrl, .glb, .ply, .obj or .stl (by extension)");
    cmd->add_option("--texture", options->texture_path, "Left image projected on the model (same size as the disparity)");
    cmd->add_option("--width-mm", options->params.width_mm, "Model width in mm")->capture_default_str();
    cmd->add_option("--height-mm", options->params.height_mm, "Relief height range in mm (farthest 0, nearest this)")
        ->capture_default_str();
    cmd->add_option("--base-mm", options->export_options.base_mm, "STL base thickness under the relief, mm")
        ->capture_default_str();
    cmd->add_option("--step", options->params.step_px, "Grid step in px")->capture_default_str();
    cmd->add_option("--map", options->map, "Disparity to height: linear, depth (linear in depth) or compressed")
        ->capture_default_str();
    cmd->add_option("--compression", options->params.mapping.compression, "k of the compressed map ln(1+k t)/ln(1+k)")
        ->capture_default_str();
    cmd->add_option("--focal-baseline", options->params.mapping.focal_baseline_px_mm,
                    "f (px) x B (mm) of the pair (videt calibrate prints it): the depth range in mm, and with "
                    "--depth-scale the heights");
    cmd->add_option("--calibration", options->calibration, "CALIB.json (videt calibrate): f x B from it");
    cmd->add_option("--depth-scale", options->depth_scale,
                    "With --map depth and f x B: a metric relief at 1:N of the scene's depth (heights ignore --height-mm)");
    cmd->add_option("--depth-range-mm", options->params.mapping.depth_range_mm,
                    "With --depth-scale: the scene depth behind the nearest point kept (farther is flat), mm");
    cmd->add_option("--disparity-range", options->disparity_range, "Fixed disparity range MIN MAX in px (default: the data's)")
        ->expected(2);
    cmd->add_option("--invalid", options->invalid, "Invalid samples: fill (from the background side) or drop (their cells)")
        ->capture_default_str();
    cmd->add_option("--disparity-scale,--gt-scale", options->disparity_scale,
                    "For PNG/PNM input: disparity = value / scale, 0 = invalid (--gt-scale is an alias)");
    cmd->add_option("--render", options->render_path, "Write a shaded picture of the model from a rotated view (PNG)");
    cmd->add_option("--render-size", options->render_size, "Picture size WIDTHxHEIGHT in px")->capture_default_str();
    cmd->add_option("--view", options->view, "Rotated view YAW PITCH in degrees (default 40 20; 0 0 = front)")->expected(2);
    cmd->add_flag("--json", options->json, "Print vertex and triangle counts and the bounding box (mm) as JSON");
    cmd->callback([options, &action] { action = [options] { return run_relief(*options); }; });
}

}  // namespace videt::cli
