#pragma once
// Registers the VSA parameters (videt::stereo::StereoParams) as command-line options, shared
// by every subcommand that runs the matcher.
#include <CLI/CLI.hpp>

#include "videt/stereo/params.hpp"

namespace videt::cli {

inline void add_stereo_params(CLI::App& cmd, stereo::StereoParams& p, bool with_range = true) {
    if (with_range) {
        cmd.add_option("--max-disparity", p.max_disparity, "Largest disparity searched, px (inclusive)")->capture_default_str();
        cmd.add_option("--min-disparity", p.min_disparity, "Smallest disparity searched, px")->capture_default_str();
    }
    cmd.add_option("--window", p.window, "SAD window side, px (odd, 3..15)")->capture_default_str();
    cmd.add_option("--cost-truncation", p.cost_truncation,
                   "Largest |L - R| a pixel adds to a window's cost, gray levels (1..255; 255: plain SAD)")
        ->capture_default_str();
    cmd.add_option("--norm-window", p.norm_window, "Side of the window whose mean is subtracted (odd, 3..31)")->capture_default_str();
    cmd.add_option("--lr-tolerance", p.left_right_tolerance_px, "Left-right check tolerance, px")->capture_default_str();
    cmd.add_option("--texture-variance", p.texture_min_variance, "Texture check: minimum window variance, gray levels^2")->capture_default_str();
    cmd.add_option("--median", p.median_window, "Median filter side (0 or 1: off)")->capture_default_str();
    cmd.add_option("--smooth", p.smooth_window, "Separable median of the dense map after the fill, taps (0 or 1: off)")->capture_default_str();
    cmd.add_option("--fill-gradient", p.fill_max_gradient, "Largest disparity gradient interpolated across a hole, px/px")->capture_default_str();
    cmd.add_flag("!--no-lr-check", p.left_right_check, "Disable the left-right consistency check");
    cmd.add_flag("!--no-texture-check", p.texture_check, "Disable the texture check");
    cmd.add_flag("!--no-uniqueness", p.uniqueness_check, "Disable the uniqueness check");
    cmd.add_flag("!--no-subpixel", p.subpixel, "Disable 1/4 px refinement");
    cmd.add_flag("!--no-fill", p.fill, "Leave unmatched pixels invalid in the final map");
    cmd.add_option_function<std::string>(
           "--simd",
           [&p](const std::string& name) {
               if (!parse_simd(name.c_str(), p.simd))
                   throw CLI::ValidationError("--simd", "'" + name + "' is not one of scalar, sse2, avx2, avx512, best");
           },
           "Kernels: scalar, sse2, avx2, avx512 or best (all give identical maps)")
        ->default_str("best");
}

}  // namespace videt::cli
