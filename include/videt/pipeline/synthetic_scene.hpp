#pragma once
// The built-in synthetic scene, needing no data (like the paper's Fig. 5): a person-like figure
// made of ellipses standing before furniture (a cabinet, a table) and a wall, with one object (a
// box) on scripted motion — nearer, farther, sideways. Every surface is fronto-parallel and
// textured in its own coordinates (a moving object carries its texture along), so both views,
// occlusions and the ground-truth disparity are exact. 640×480 with disparities up to 64 by
// default; deterministic for a seed (texture and sensor noise).
#include <cstdint>
#include <vector>

#include "videt/image.hpp"
#include "videt/pipeline/source.hpp"
#include "videt/synthetic.hpp"

namespace videt::pipeline {

// One key of a moving object's script: at time_s it is at (center_x_px, center_y_px) in the
// left image with disparity disparity_px (larger = nearer).
struct MotionKey {
    double time_s = 0.0;
    double center_x_px = 0.0, center_y_px = 0.0;
    double disparity_px = 0.0;
};

// A shape that follows its keys: linearly between them (smooth) or jumping at each key (steps);
// before the first key it holds the first, after the last it holds the last, or with
// period_s > 0 the script repeats.
struct MovingObject {
    SyntheticShape shape;  // kind, size and texture; position and disparity come from the keys
    std::vector<MotionKey> keys;
    bool smooth = true;
    double period_s = 0.0;
    MotionKey at(double time_s) const;
};

struct DynamicScene {
    SyntheticScene still;  // the wall (background plane) and every shape that does not move
    std::vector<MovingObject> moving;
    SyntheticScene at(double time_s) const;  // the still scene plus every moving object placed for that time
};

// The person scene for a size and disparity range 0..max_disparity (inclusive, px), depths as
// shares of the range's size R = max_disparity + 1: wall at 0.10–0.22·R (top to bottom), cabinet
// and table at ~0.3·R, the person at ~0.45·R, the box in front at the right, on an 8 s loop:
// still, nearer (to 0.85·R), farther (to 0.35·R), sideways and back.
DynamicScene person_scene(int width, int height, int max_disparity, std::uint32_t seed = 1);
// Where the moving box's centre is at time 0 in the left image (px), for paths and tests.
double person_scene_box_x_px(int width);
double person_scene_box_y_px(int height);

// A fast renderer of SyntheticScene into SyntheticFrame (same pictures' kind as render_synthetic:
// value-noise textures, Gaussian-like sensor noise), for video rates: textures are tabulated once
// per seed, shapes are drawn as row spans back to front, and nothing is allocated once the
// frame has the scene's size. Textures are attached to each shape's centre (they move with it).
class SceneRenderer {
public:
    void render(const SyntheticScene& scene, std::int64_t frame_index, SyntheticFrame& out);

private:
    struct Tile {
        std::uint32_t seed;
        std::vector<float> values;  // kTile × kTile gray levels
    };
    const float* tile(std::uint32_t seed);
    void mark_changed_rows(const SyntheticScene& scene);  // row_changed_: rows to draw again
    void draw_row(const SyntheticScene& scene, int y);    // gray_ and truth_ of row y
    std::vector<Tile> tiles_;
    std::vector<float> noise_;          // a table of N(0, 1) samples, indexed by pixel and frame
    std::vector<int> order_;            // shapes sorted farthest first
    // The last frame's noise-free gray values of each view and its ground truth, kept for the
    // rows no moving shape touches, and the scene they were drawn from.
    ImageF32 gray_[2], truth_;
    SyntheticScene cached_;
    bool cache_valid_ = false;
    std::vector<std::uint8_t> row_changed_;
};

// StereoSource of a DynamicScene, frame k at time k / rate. Frames carry the ground truth.
class SyntheticSource final : public StereoSource {
public:
    SyntheticSource(DynamicScene scene, double frame_rate_hz, std::string name);
    std::string description() const override;
    int width() const override { return scene_.still.width; }
    int height() const override { return scene_.still.height; }
    double frame_rate_hz() const override { return rate_hz_; }
    bool next(StereoFrame& frame) override;
    const DynamicScene& scene() const { return scene_; }

private:
    DynamicScene scene_;
    double rate_hz_;
    std::string name_;
    SceneRenderer renderer_;
    SyntheticFrame rendered_;
    SyntheticScene placed_;
    std::int64_t next_index_ = 0;
};

}  // namespace videt::pipeline
