#include "videt/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "hash.hpp"

namespace videt {
namespace {

using detail::hash_point;

// Value noise in [0, 1]: random values on a grid of `cell` px, bilinearly interpolated.
double value_noise(double x, double y, double cell, std::uint32_t seed) {
    const double gx = x / cell, gy = y / cell;
    const double fx = std::floor(gx), fy = std::floor(gy);
    const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
    const double tx = gx - fx, ty = gy - fy;
    auto v = [&](int dx, int dy) { return (hash_point(ix + dx, iy + dy, seed) >> 8) / double(1 << 24); };
    const double top = v(0, 0) * (1 - tx) + v(1, 0) * tx;
    const double bottom = v(0, 1) * (1 - tx) + v(1, 1) * tx;
    return top * (1 - ty) + bottom * ty;
}

// Surface texture: three octaves of value noise, 0..255, at surface coordinates (u, v).
double texture(double u, double v, std::uint32_t seed) {
    const double t = 0.45 * value_noise(u, v, 16, seed) + 0.35 * value_noise(u, v, 5, seed + 1) +
                     0.20 * value_noise(u, v, 2, seed + 2);
    return 30 + 200 * t;
}

bool covers(const SyntheticShape& s, double x, double y) {
    const double dx = (x - s.center_x_px) / s.half_width_px, dy = (y - s.center_y_px) / s.half_height_px;
    return s.kind == SyntheticShape::Kind::ellipse ? dx * dx + dy * dy <= 1.0 : std::fabs(dx) <= 1 && std::fabs(dy) <= 1;
}

}  // namespace

SyntheticFrame render_synthetic(const SyntheticScene& scene) {
    const int w = scene.width, h = scene.height;
    SyntheticFrame f{ImageU8(w, h), ImageU8(w, h), ImageF32(w, h)};
    std::mt19937 rng(scene.noise_seed);
    std::normal_distribution<double> noise(0.0, scene.noise_gray_levels);
    auto quantise = [&](double v) {
        if (scene.noise_gray_levels > 0) v += noise(rng);
        return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    };
    for (int y = 0; y < h; ++y) {
        const double t = h > 1 ? double(y) / (h - 1) : 0.0;
        const double d_bg = scene.background_disparity_top_px * (1 - t) + scene.background_disparity_bottom_px * t;
        for (int view = 0; view < 2; ++view) {
            for (int x = 0; x < w; ++x) {
                // In the left view the surface point is at x; in the right view a surface of
                // disparity d seen at x is the point at left x + d.
                double best_d = d_bg;
                double value = texture(x + (view ? d_bg : 0.0), y, scene.background_seed);
                for (const SyntheticShape& s : scene.shapes) {
                    const double lx = x + (view ? s.disparity_px : 0.0);
                    if (s.disparity_px > best_d && covers(s, lx, y)) {
                        best_d = s.disparity_px;
                        value = texture(lx, y, s.texture_seed);
                    }
                }
                if (view == 0) {
                    f.left(x, y) = quantise(value);
                    f.disparity(x, y) = static_cast<float>(best_d);
                } else {
                    f.right(x, y) = quantise(value);
                }
            }
        }
    }
    return f;
}

SyntheticScene textured_planes_scene(int width, int height, int max_disparity, std::uint32_t seed) {
    SyntheticScene s;
    s.width = width;
    s.height = height;
    s.background_seed = seed;
    s.noise_seed = seed + 100;
    const double dmax = max_disparity;
    s.background_disparity_top_px = 0.08 * dmax;
    s.background_disparity_bottom_px = 0.25 * dmax;
    using K = SyntheticShape::Kind;
    const double W = width, H = height;
    s.shapes = {
        {K::rectangle, 0.25 * W, 0.35 * H, 0.14 * W, 0.20 * H, 0.40 * dmax, seed + 11},
        {K::ellipse, 0.62 * W, 0.45 * H, 0.16 * W, 0.25 * H, 0.62 * dmax, seed + 12},
        {K::ellipse, 0.45 * W, 0.72 * H, 0.10 * W, 0.12 * H, 0.85 * dmax, seed + 13},
        {K::rectangle, 0.85 * W, 0.75 * H, 0.08 * W, 0.15 * H, 0.98 * dmax, seed + 14},
    };
    return s;
}

}  // namespace videt
