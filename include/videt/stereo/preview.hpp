#pragma once
// Pictures of disparity maps for people to look at.
#include "videt/image.hpp"

namespace videt::stereo {

// The paper's Fig. 4 encoding: 8-bit gray, levels 1..255 spread linearly over
// [min_disparity, max_disparity] (brighter = larger disparity = closer), 0 = invalid (+inf/NaN).
ImageU8 disparity_preview(const ImageF32& disparity, float min_disparity, float max_disparity);

// The same range through a perceptual blue-to-red colour map (RGB); invalid pixels black.
ImageU8 disparity_preview_color(const ImageF32& disparity, float min_disparity, float max_disparity);

// The semi-dense map in gray with each rejected pixel coloured by its reason (RGB):
// border = blue, texture = yellow, left-right = red, uniqueness = magenta.
ImageU8 rejection_preview(const ImageF32& semi_dense, const ImageU8& rejection, float min_disparity,
                          float max_disparity);

// |d - d_gt| as a picture (RGB): black = no ground truth, gray = error <= 1 px,
// orange = 1..2 px, red = over 2 px or no estimate. Ground truth <= 0 or non-finite = none.
ImageU8 error_preview(const ImageF32& disparity, const ImageF32& ground_truth);

}  // namespace videt::stereo
