#pragma once
// Synthetic rectified stereo pairs with exact ground-truth disparity, needing no data: textured
// fronto-parallel shapes (ellipses, rectangles) in front of a background plane whose disparity
// changes linearly from the top row to the bottom row. Texture is attached to each surface, so
// both views and occlusions are exact. Deterministic for a seed.
#include <cstdint>
#include <vector>

#include "videt/image.hpp"

namespace videt {

struct SyntheticShape {
    enum class Kind { ellipse, rectangle } kind = Kind::ellipse;
    double center_x_px = 0, center_y_px = 0;  // in the left image
    double half_width_px = 10, half_height_px = 10;
    double disparity_px = 20;  // larger = nearer; the nearest shape covers the others
    std::uint32_t texture_seed = 1;
    bool operator==(const SyntheticShape&) const = default;
};

struct SyntheticScene {
    int width = 640;
    int height = 480;
    double background_disparity_top_px = 6;     // far wall at the top row...
    double background_disparity_bottom_px = 14; // ...nearer floor at the bottom row
    std::uint32_t background_seed = 7;
    double noise_gray_levels = 1.0;  // std. dev. of independent sensor noise added to each view
    std::uint32_t noise_seed = 11;
    std::vector<SyntheticShape> shapes;
};

struct SyntheticFrame {
    ImageU8 left, right;   // 8-bit gray
    ImageF32 disparity;    // exact left-referenced disparity, px
};

SyntheticFrame render_synthetic(const SyntheticScene& scene);

// A textured scene for speed and accuracy checks: background plane plus a few shapes spread over
// the disparity range [0, max_disparity].
SyntheticScene textured_planes_scene(int width, int height, int max_disparity, std::uint32_t seed = 1);

}  // namespace videt
