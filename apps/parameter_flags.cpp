// The `videt` command's name for each library parameter that a videt::ParameterError names:
// one flag per parameter, the same in every subcommand.
#include "parameter_flags.hpp"

#include <string_view>
#include <utility>

namespace videt::cli {
namespace {

constexpr std::pair<std::string_view, std::string_view> kFlags[] = {
    {"source", "--source"},
    {"path", "--path"},
    {"device", "--device"},
    {"disparity_scale", "--disparity-scale"},
    {"SourceOptions::frame_rate_hz", "--fps"},
    {"SourceOptions::max_disparity", "--max-disparity"},
    {"SourceOptions::width", "--synthetic-size"},
    {"SourceOptions::height", "--synthetic-size"},
    {"StereoParams::min_disparity", "--min-disparity"},
    {"StereoParams::max_disparity", "--max-disparity"},
    {"StereoParams::window", "--window"},
    {"StereoParams::norm_window", "--norm-window"},
    {"StereoParams::cost_truncation", "--cost-truncation"},
    {"StereoParams::left_right_tolerance_px", "--lr-tolerance"},
    {"StereoParams::texture_min_variance", "--texture-variance"},
    {"StereoParams::median_window", "--median"},
    {"StereoParams::smooth_window", "--smooth"},
    {"StereoParams::simd", "--simd"},
    {"StereoParams::fill_max_gradient", "--fill-gradient"},
    {"ReliefParams::step_px", "--step"},
    {"ReliefParams::width_mm", "--width-mm"},
    {"ReliefParams::height_mm", "--height-mm"},
    {"HeightMapOptions::kind", "--map"},
    {"HeightMapOptions::compression", "--compression"},
    {"HeightMapOptions::focal_baseline_px_mm", "--focal-baseline"},
    {"HeightMapOptions::depth_scale", "--depth-scale"},
    {"HeightMapOptions::depth_range_mm", "--depth-range-mm"},
    {"HeightMapOptions::disparity_range", "--disparity-range"},
    {"RenderOptions::size", "--render-size"},
    {"RenderOptions::view", "--view"},
    {"ExportOptions::base_mm", "--base-mm"},
    {"ReliefInputOptions::crop_px", "--crop-px"},
    {"ExploreOptions::seconds", "--seconds"},
    {"ExplorationPath::raster_spacing_mm", "--raster-spacing-mm"},
    {"VirtualUserParams::speed_mm_s", "--speed-mm-s"},
    {"PipelineSettings::seconds", "--seconds"},
    {"PipelineSettings::stereo_threads", "--stereo-threads"},
    {"PipelineSettings::record_every", "--record-every"},
    {"PipelineSettings::record_dir", "--record"},
    {"PipelineSettings::path", "--path"},
    {"PipelineSettings::device", "--device"},
};

}  // namespace

std::string flag_for(const std::string& parameter) {
    for (const auto& [name, flag] : kFlags)
        if (name == parameter) return std::string(flag);
    return parameter;
}

}  // namespace videt::cli
