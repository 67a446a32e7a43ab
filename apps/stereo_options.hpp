#pragma once
// Registers the VSA parameters (videt::stereo::StereoParams) as command-line options, shared
// by every subcommand that runs the matcher.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include "videt/calibration/calibration.hpp"
#include "videt/error.hpp"
#include "videt/simd.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/stereo/params.hpp"

namespace videt::cli {

// --simd NAME: the VSA's kernels by level name (parse_simd; default best), a name that is none
// refused as a parse error naming --simd. Shared with bench_stereo.
inline void add_simd_option(CLI::App& cmd, SimdLevel& simd, const std::string& help) {
    cmd.add_option_function<std::string>(
           "--simd",
           [&simd](const std::string& name) {
               if (!parse_simd(name.c_str(), simd))
                   throw CLI::ValidationError("--simd", "'" + name + "' is not one of scalar, sse2, avx2, avx512, best");
           },
           help)
        ->default_str("best");
}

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
    add_simd_option(cmd, p.simd, "Kernels: scalar, sse2, avx2, avx512 or best (all give identical maps)");
}

// --nearest-mm: the search range from a calibration and the nearest depth wanted (`videt stereo`
// and `videt run`, with --calibration).
inline void add_nearest_option(CLI::App& cmd, double& nearest_mm) {
    cmd.add_option("--nearest-mm", nearest_mm,
                   "With --calibration: the nearest depth to match, mm; sets --max-disparity to its disparity f*B/Z, "
                   "rounded up, plus 1");
}

// Refuses --nearest-mm without a calibration or with an explicit --max-disparity.
inline void check_nearest_option(double nearest_mm, const std::string& calibration, bool max_disparity_given) {
    if (nearest_mm == 0.0) return;
    if (calibration.empty()) throw Error("--nearest-mm: needs --calibration (the focal length and baseline)");
    if (max_disparity_given) throw Error("--nearest-mm: not with --max-disparity (it sets the search range itself)");
}

// The max_disparity --nearest-mm gives with a calibration, checked against what the matcher
// searches on `width` px wide views (StereoParams::validate: below the width, at most 4000, not
// below --min-disparity); videt::Error naming the option otherwise.
inline int max_disparity_for_nearest(const calibration::StereoCalibration& c, double nearest_mm,
                                     const stereo::StereoParams& params, int width) {
    const long long levels = c.max_disparity_for_depth(nearest_mm, "--nearest-mm");
    const int most = std::min(width - 1, 4000);
    char text[256];
    if (levels > most) {
        std::snprintf(text, sizeof text,
                      "--nearest-mm: %g mm is at %.1f px of disparity (f*B %.0f px*mm): more than the matcher searches in "
                      "%d px wide views (%d px, down to %.0f mm)",
                      nearest_mm, c.disparity_at_depth_px(nearest_mm), c.focal_baseline_px_mm(), width, most,
                      c.depth_at_disparity_mm(most - 1));
        throw Error(text);
    }
    if (levels < params.min_disparity) {
        std::snprintf(text, sizeof text, "--nearest-mm: %g mm is at %.1f px of disparity, below --min-disparity %d", nearest_mm,
                      c.disparity_at_depth_px(nearest_mm), params.min_disparity);
        throw Error(text);
    }
    return static_cast<int>(levels);
}

// The warning line (stderr) for a search range that ends before the scene's nearest: `share` of
// the matched pixels at its last disparity (stereo::StereoResult), what lies nearer matched at
// the wrong disparity (too far). `counted` says over what, when not one pair.
inline void warn_saturated(const char* command, double share, int max_disparity, const calibration::StereoCalibration* c,
                           const std::string& counted = "") {
    char reach[96] = "";
    if (c) std::snprintf(reach, sizeof reach, " (%.0f mm with the calibration)", c->depth_at_disparity_mm(max_disparity));
    std::fprintf(stderr,
                 "%s: warning: %.1f%% of the matched pixels%s are at the search range's last disparity (%d px): the "
                 "scene is nearer than the range reaches%s and is matched too far; search further with %s\n",
                 command, 100.0 * share, counted.c_str(), max_disparity, reach,
                 c ? "--nearest-mm (the nearest depth, mm) or a larger --max-disparity"
                   : "a larger --max-disparity (or --calibration C --nearest-mm Z)");
}

}  // namespace videt::cli
