// The built-in person scene, its scripted motion, and a fast span renderer of synthetic scenes.
#include "videt/pipeline/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "core/gray_level.hpp"
#include "core/hash.hpp"
#include "videt/error.hpp"

namespace videt::pipeline {
namespace {

constexpr int kTile = 512;  // texture tile side, px (textures repeat beyond it: far past any disparity)
constexpr int kNoiseTable = 1 << 16;

using detail::hash_point;
constexpr std::uint32_t mix(std::uint32_t h) { return detail::mix_bits(h); }

// Value noise on a grid of `cell` px, periodic over kTile (cell divides kTile or nearly).
double value_noise(int x, int y, int cell, std::uint32_t seed) {
    const int cells = kTile / cell;
    const double gx = double(x) / cell, gy = double(y) / cell;
    const int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
    const double tx = gx - ix, ty = gy - iy;
    auto v = [&](int dx, int dy) {
        return (hash_point((ix + dx) % cells, (iy + dy) % cells, seed) >> 8) / double(1 << 24);
    };
    const double top = v(0, 0) * (1 - tx) + v(1, 0) * tx;
    const double bottom = v(0, 1) * (1 - tx) + v(1, 1) * tx;
    return top * (1 - ty) + bottom * ty;
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

MotionKey MovingObject::at(double time_s) const {
    if (keys.empty()) return MotionKey{time_s, shape.center_x_px, shape.center_y_px, shape.disparity_px};
    double t = time_s;
    if (period_s > 0.0) t = keys.front().time_s + std::fmod(std::max(0.0, t - keys.front().time_s), period_s);
    if (t <= keys.front().time_s) return keys.front();
    for (std::size_t k = 1; k < keys.size(); ++k) {
        if (t < keys[k].time_s) {
            const MotionKey& a = keys[k - 1];
            if (!smooth) return a;
            const MotionKey& b = keys[k];
            const double f = (t - a.time_s) / (b.time_s - a.time_s);
            return MotionKey{t, lerp(a.center_x_px, b.center_x_px, f), lerp(a.center_y_px, b.center_y_px, f),
                             lerp(a.disparity_px, b.disparity_px, f)};
        }
    }
    return keys.back();
}

SyntheticScene DynamicScene::at(double time_s) const {
    SyntheticScene s = still;
    for (const MovingObject& m : moving) {
        const MotionKey k = m.at(time_s);
        SyntheticShape shape = m.shape;
        shape.center_x_px = k.center_x_px;
        shape.center_y_px = k.center_y_px;
        shape.disparity_px = k.disparity_px;
        s.shapes.push_back(shape);
    }
    return s;
}

double person_scene_box_x_px(int width) { return 0.80 * width; }
double person_scene_box_y_px(int height) { return 0.42 * height; }

DynamicScene person_scene(int width, int height, int max_disparity, std::uint32_t seed) {
    if (width < 64 || height < 48) throw ParameterError("SourceOptions::width", "the synthetic scene must be at least 64x48 px");
    if (max_disparity < 7 || max_disparity >= width - 1)
        throw ParameterError("SourceOptions::max_disparity", "the synthetic scene needs 7 <= max disparity < width - 1");
    DynamicScene d;
    SyntheticScene& s = d.still;
    // Depths are laid out as shares of the search range's size, max_disparity + 1 levels; the
    // nearest (0.85 of it) stays inside the range.
    const double W = width, H = height, D = max_disparity + 1.0;
    s.width = width;
    s.height = height;
    s.background_seed = seed;
    s.noise_seed = seed + 100;
    s.background_disparity_top_px = 0.10 * D;     // the wall, leaning back at the top...
    s.background_disparity_bottom_px = 0.22 * D;  // ...toward the floor in front
    using K = SyntheticShape::Kind;
    std::uint32_t t = seed + 10;
    auto add = [&](K kind, double cx, double cy, double hw, double hh, double disparity) {
        s.shapes.push_back({kind, cx * W, cy * H, hw * W, hh * H, disparity * D, t++});
    };
    // Furniture: a cabinet on the left, a table behind the person.
    add(K::rectangle, 0.22, 0.55, 0.07, 0.22, 0.30);
    add(K::rectangle, 0.55, 0.63, 0.17, 0.025, 0.32);  // table top
    add(K::rectangle, 0.40, 0.80, 0.012, 0.15, 0.32);  // legs
    add(K::rectangle, 0.70, 0.80, 0.012, 0.15, 0.32);
    // The person: head, neck, torso, arms, legs.
    add(K::ellipse, 0.47, 0.17, 0.040, 0.065, 0.46);
    add(K::rectangle, 0.47, 0.25, 0.015, 0.030, 0.45);
    add(K::ellipse, 0.47, 0.42, 0.075, 0.160, 0.45);
    add(K::ellipse, 0.385, 0.42, 0.022, 0.140, 0.44);
    add(K::ellipse, 0.555, 0.42, 0.022, 0.140, 0.44);
    add(K::ellipse, 0.445, 0.76, 0.028, 0.170, 0.44);
    add(K::ellipse, 0.495, 0.76, 0.028, 0.170, 0.44);
    // The box on scripted motion, 8 s loop: still, nearer, farther, sideways, back.
    MovingObject box;
    box.shape = {K::rectangle, 0, 0, 0.07 * W, 0.09 * H, 0, t++};
    const double x0 = person_scene_box_x_px(width), y0 = person_scene_box_y_px(height);
    box.keys = {{0.0, x0, y0, 0.60 * D},       {1.5, x0, y0, 0.60 * D}, {2.5, x0, y0, 0.85 * D},
                {3.5, x0, y0, 0.85 * D},       {4.5, x0, y0, 0.35 * D}, {5.5, x0, y0, 0.35 * D},
                {6.5, 0.68 * W, y0, 0.60 * D}, {8.0, x0, y0, 0.60 * D}};
    box.period_s = 8.0;
    d.moving.push_back(box);
    return d;
}

const float* SceneRenderer::tile(std::uint32_t seed) {
    for (const Tile& t : tiles_)
        if (t.seed == seed) return t.values.data();
    Tile t{seed, std::vector<float>(static_cast<std::size_t>(kTile) * kTile)};
    for (int v = 0; v < kTile; ++v)
        for (int u = 0; u < kTile; ++u) {
            const double n = 0.45 * value_noise(u, v, 16, seed) + 0.35 * value_noise(u, v, 4, seed + 1) +
                             0.20 * value_noise(u, v, 2, seed + 2);
            t.values[static_cast<std::size_t>(v) * kTile + u] = static_cast<float>(30 + 200 * n);
        }
    tiles_.push_back(std::move(t));
    return tiles_.back().values.data();
}

namespace {

// Bilinear samples of a periodic tile along a row: out[x] = the sample at (x + shift - origin, v),
// px, for x in [x0, x1]. The row's tile rows and vertical weight are taken once; each pixel's
// arithmetic is the single sample's (the same values, bit for bit).
inline void sample_row(const float* tile, double shift, double origin, double v, int x0, int x1, float* out) {
    const double fv = std::floor(v);
    const int iv = static_cast<int>(fv) & (kTile - 1), iv1 = (iv + 1) & (kTile - 1);
    const float tv = static_cast<float>(v - fv);
    const float* r0 = tile + static_cast<std::size_t>(iv) * kTile;
    const float* r1 = tile + static_cast<std::size_t>(iv1) * kTile;
    for (int x = x0; x <= x1; ++x) {
        const double u = x + shift - origin;
        // floor(u) by truncation (|u| is far below 2^62 here), one step down for negatives.
        auto whole = static_cast<std::int64_t>(u);
        whole -= static_cast<double>(whole) > u;
        const double fu = static_cast<double>(whole);
        const int iu = static_cast<int>(whole) & (kTile - 1), iu1 = (iu + 1) & (kTile - 1);
        const float tu = static_cast<float>(u - fu);
        const float top = r0[iu] + (r0[iu1] - r0[iu]) * tu;
        const float bottom = r1[iu] + (r1[iu1] - r1[iu]) * tu;
        out[x] = top + (bottom - top) * tv;
    }
}

}  // namespace

void SceneRenderer::mark_changed_rows(const SyntheticScene& scene) {
    const int h = scene.height;
    const bool same_frame = cache_valid_ && cached_.width == scene.width && cached_.height == h &&
                            cached_.background_disparity_top_px == scene.background_disparity_top_px &&
                            cached_.background_disparity_bottom_px == scene.background_disparity_bottom_px &&
                            cached_.background_seed == scene.background_seed &&
                            cached_.shapes.size() == scene.shapes.size();
    row_changed_.assign(static_cast<std::size_t>(h), same_frame ? 0 : 1);
    if (!same_frame) return;
    // The rows a shape may touch (one more on each side than its test below lets through).
    auto mark = [&](const SyntheticShape& s) {
        const double top = std::floor(s.center_y_px - s.half_height_px) - 1, bottom = std::ceil(s.center_y_px + s.half_height_px) + 1;
        if (!(bottom >= 0 && top < h)) return;
        for (int y = static_cast<int>(std::max(0.0, top)); y <= static_cast<int>(std::min<double>(h - 1, bottom)); ++y)
            row_changed_[static_cast<std::size_t>(y)] = 1;
    };
    for (std::size_t i = 0; i < scene.shapes.size(); ++i)
        if (scene.shapes[i] != cached_.shapes[i]) {
            mark(cached_.shapes[i]);
            mark(scene.shapes[i]);
        }
}

void SceneRenderer::draw_row(const SyntheticScene& scene, int y) {
    const int w = scene.width, h = scene.height;
    const float* bg_tile = tile(scene.background_seed);
    const double t = h > 1 ? double(y) / (h - 1) : 0.0;
    const double d_bg = scene.background_disparity_top_px * (1 - t) + scene.background_disparity_bottom_px * t;
    float* gt = truth_.row(y);
    for (int x = 0; x < w; ++x) gt[x] = static_cast<float>(d_bg);
    for (int view = 0; view < 2; ++view) {
        // The row's gray values, drawn back to front.
        float* value = gray_[view].row(y);
        const double shift_bg = view ? d_bg : 0.0;
        sample_row(bg_tile, shift_bg, 0.0, y, 0, w - 1, value);
        for (int k : order_) {
            const SyntheticShape& s = scene.shapes[k];
            if (!(s.disparity_px > d_bg)) continue;  // behind the wall: never seen
            const double dy = (y - s.center_y_px) / s.half_height_px;
            if (std::fabs(dy) > 1.0) continue;
            const double half = s.kind == SyntheticShape::Kind::ellipse ? s.half_width_px * std::sqrt(1.0 - dy * dy)
                                                                        : s.half_width_px;
            const double shift = view ? s.disparity_px : 0.0;
            const int x0 = std::max(0, static_cast<int>(std::ceil(s.center_x_px - half - shift)));
            const int x1 = std::min(w - 1, static_cast<int>(std::floor(s.center_x_px + half - shift)));
            if (x1 < x0) continue;
            const double v = y - s.center_y_px;
            sample_row(tile(s.texture_seed), shift, s.center_x_px, v, x0, x1, value);
            if (view == 0)
                for (int x = x0; x <= x1; ++x) gt[x] = static_cast<float>(s.disparity_px);
        }
    }
}

void SceneRenderer::render(const SyntheticScene& scene, std::int64_t frame_index, SyntheticFrame& out) {
    const int w = scene.width, h = scene.height;
    out.left.resize(w, h);
    out.right.resize(w, h);
    out.disparity.resize(w, h);
    if (noise_.empty()) {
        std::mt19937 rng(12345);
        std::normal_distribution<float> normal(0.0f, 1.0f);
        noise_.resize(kNoiseTable);
        for (float& n : noise_) n = normal(rng);
    }
    const std::size_t n_shapes = scene.shapes.size();
    order_.resize(n_shapes);
    for (std::size_t i = 0; i < n_shapes; ++i) order_[i] = static_cast<int>(i);
    // Farthest first; among equal disparities the first listed is drawn last (it wins, as in
    // render_synthetic).
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
        const double da = scene.shapes[a].disparity_px, db = scene.shapes[b].disparity_px;
        return da != db ? da < db : a > b;
    });
    // Tiles for every shape first (the vector may grow), then pointers.
    tile(scene.background_seed);
    for (const SyntheticShape& s : scene.shapes) tile(s.texture_seed);
    // The noise-free rows are drawn again only where a shape moved (or everything changed): a
    // row no changed shape touches draws the same values, so the last frame's are kept.
    mark_changed_rows(scene);
    for (auto* image : {&gray_[0], &gray_[1], &truth_}) image->resize(w, h);
    for (int y = 0; y < h; ++y)
        if (row_changed_[static_cast<std::size_t>(y)]) draw_row(scene, y);
    cached_ = scene;  // the shapes' storage is reused from the second frame on
    cache_valid_ = true;
    // Every frame's own sensor noise, then quantisation.
    const float noise_gain = static_cast<float>(scene.noise_gray_levels);
    const std::uint32_t frame_seed = mix(scene.noise_seed * 0x9E3779B9u ^ static_cast<std::uint32_t>(frame_index));
    for (int y = 0; y < h; ++y) {
        std::copy(truth_.row(y), truth_.row(y) + w, out.disparity.row(y));
        for (int view = 0; view < 2; ++view) {
            const float* value = gray_[view].row(y);
            std::uint8_t* px = (view ? out.right : out.left).row(y);
            const std::uint32_t row_seed = frame_seed ^ (static_cast<std::uint32_t>(y) * 0x85EBCA6Bu) ^
                                           (static_cast<std::uint32_t>(view) * 0xC2B2AE35u);
            for (int x = 0; x < w; ++x) {
                float g = value[x];
                if (noise_gain > 0) g += noise_gain * noise_[mix(row_seed + static_cast<std::uint32_t>(x)) & (kNoiseTable - 1)];
                px[x] = detail::gray_level(g);
            }
        }
    }
}

SyntheticSource::SyntheticSource(DynamicScene scene, double frame_rate_hz, std::string name)
    : scene_(std::move(scene)), rate_hz_(frame_rate_hz), name_(std::move(name)) {
    if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) throw ParameterError("SourceOptions::frame_rate_hz", "must be a positive number");
}

std::string SyntheticSource::description() const {
    return "synthetic:" + name_ + " (" + std::to_string(width()) + "x" + std::to_string(height()) + ", exact ground truth)";
}

bool SyntheticSource::next(StereoFrame& frame) {
    const std::int64_t k = next_index_++;
    const double t = static_cast<double>(k) / rate_hz_;
    placed_ = scene_.at(t);
    renderer_.render(placed_, k, rendered_);
    std::swap(frame.left, rendered_.left);
    std::swap(frame.right, rendered_.right);
    std::swap(frame.ground_truth_px, rendered_.disparity);
    frame.index = k;
    frame.source_time_s = t;
    return true;
}

}  // namespace videt::pipeline
