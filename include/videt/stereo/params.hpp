#pragma once
// StereoParams: every setting of the Videt Stereo Algorithm (VSA), with the project's defaults.
// Disparities are in pixels, left-referenced: left (x, y) matches right (x - d, y).
#include <cstdint>
#include <string>

#include "videt/simd.hpp"

namespace videt::stereo {

// The largest view the matcher takes: 2^24 pixels (4096 x 4096; the paper's cameras give
// 640 x 480, Middlebury's full-size scenes about 3000 x 2000). Its buffers take about 20 bytes a
// pixel: `videt stereo` on a 4096 x 4096 pair peaks at 410 MB (1.1 s on 2 threads, 64 levels).
// `videt stereo` and the pair sources check it from the files' headers before decoding them
// (check_stereo_pair_files, image_io.hpp).
inline constexpr std::int64_t kMaxStereoPixels = std::int64_t{1} << 24;

// Defaults were chosen on the 13 bundled Middlebury scenes (docs/stereo.md): one set for all.
struct StereoParams {
    int min_disparity = 0;
    int max_disparity = 63;     // inclusive; must be < image width
    int window = 9;             // SAD window side (odd, 3..15)
    int norm_window = 7;        // side of the window whose mean is subtracted (odd, 3..31)
    // The largest |L - R| one pixel adds to a window's cost, gray levels of the normalised views
    // (1..255; 255: plain SAD). Truncation makes the cost robust to the few pixels that differ
    // most (occlusions, specularities); 3 gave the best of the values measured on the 13 scenes
    // (docs/stereo.md), and with a 9 px window keeps every cost in a byte (docs/performance.md).
    int cost_truncation = 3;

    bool left_right_check = true;
    int left_right_tolerance_px = 1;
    bool texture_check = true;
    double texture_min_variance = 1.0;  // gray levels^2 over the norm window
    bool uniqueness_check = true;

    bool subpixel = true;       // 1/4 px refinement
    int median_window = 3;      // 0 or 1 disables; odd
    bool fill = true;           // gradient-constrained propagation into unmatched pixels
    double fill_max_gradient = 0.25;  // largest disparity step (px per px) still interpolated
    int smooth_window = 15;     // separable median of the dense map after the fill; 0 or 1 disables; odd

    SimdLevel simd = SimdLevel::best;  // kernels used; every level gives identical maps

    // Throws videt::ParameterError naming the field when a value is out of range for `width`,
    // videt::Error when the size is empty or larger than kMaxStereoPixels.
    void validate(int width, int height) const;
};

}  // namespace videt::stereo
