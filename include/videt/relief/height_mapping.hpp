#pragma once
// How disparity (px) becomes relief height (mm): nearer (larger disparity) = higher.
// The curve maps the disparity range [d_min, d_max] onto heights [0, height_mm]; disparities
// outside the range are clamped to it. The range comes from the valid data unless fixed by the
// caller (fix it for video, so that a frame's heights do not depend on what else is in view).
#include <algorithm>
#include <cmath>
#include <string>

namespace videt::relief {

enum class HeightMapKind {
    // h = H · (d − d_min) / (d_max − d_min)
    linear,
    // Linear in depth z = f·B / d, nearer = higher:
    //   h = H · (z_far − z) / (z_far − z_near) = H · (1/d_min − 1/d) / (1/d_min − 1/d_max).
    // f·B cancels out of these normalised heights. With f·B and a depth scale
    // (HeightMapOptions::depth_scale) the relief is the scene's depth at that scale instead:
    // h = s · (z_far − z) mm, H = s · (z_far − z_near). Needs d > 0: when d_min ≤ 0 the smallest
    // positive disparity of the data is used as d_min, and disparities ≤ it map to height 0.
    depth,
    // Compressed: h = H · ln(1 + k·t) / ln(1 + k), t = (d − d_min) / (d_max − d_min), k > 0.
    // Concave: a small near object keeps the top of the range (still the highest thing, with a
    // clear step at its edge) without flattening everything behind it into a few millimetres.
    // Slope at the far end k/ln(1+k), at the near end k/((1+k)·ln(1+k)) of the linear slope.
    compressed,
};

const char* to_string(HeightMapKind kind);
// "linear", "depth" or "compressed"; throws videt::Error naming `option` otherwise.
HeightMapKind parse_height_map_kind(const std::string& text, const std::string& option = "HeightMapOptions::kind");

// What the caller chooses; the range is resolved against the data by the model builder.
struct HeightMapOptions {
    HeightMapKind kind = HeightMapKind::linear;
    double compression = 4.0;            // k of the compressed curve, > 0
    double focal_baseline_px_mm = 0.0;   // f (px) · B (mm), > 0 when known (videt calibrate's f·B)
    // Metric relief (kind depth, f·B known): model mm per scene mm, 1/20 for 1:20; 0 = the
    // heights fill ReliefParams::height_mm. With it, depth_range_mm > 0 keeps that much scene
    // depth behind the nearest point (farther is height 0); 0 = the whole range of the data.
    double depth_scale = 0.0;
    double depth_range_mm = 0.0;
    bool fixed_range = false;            // true: use [disparity_min_px, disparity_max_px] below
    double disparity_min_px = 0.0;
    double disparity_max_px = 0.0;
};

// A resolved disparity → height curve. Cheap to copy; height_mm() is pure and thread-safe.
class HeightCurve {
public:
    HeightCurve() = default;
    // d_max ≤ d_min (flat data) maps every disparity to height 0.
    HeightCurve(HeightMapKind kind, double disparity_min_px, double disparity_max_px,
                double height_mm, double compression = 4.0);

    // Height in mm in [0, height_range_mm()] of a finite disparity in px.
    float height_mm(float disparity_px) const {
        if (flat_) return 0.0f;
        float x = disparity_px;
        if (kind_ == HeightMapKind::depth) {
            if (!(disparity_px > static_cast<float>(d_min_))) return 0.0f;
            x = -1.0f / disparity_px;
        }
        float t = std::clamp((x - x0_) * scale_, 0.0f, 1.0f);
        if (kind_ == HeightMapKind::compressed) t = std::min(std::log1p(static_cast<float>(k_) * t) * log_norm_, 1.0f);
        return t * static_cast<float>(height_mm_);
    }

    HeightMapKind kind() const { return kind_; }
    double disparity_min_px() const { return d_min_; }
    double disparity_max_px() const { return d_max_; }
    double height_range_mm() const { return height_mm_; }
    double compression() const { return k_; }

private:
    HeightMapKind kind_ = HeightMapKind::linear;
    double d_min_ = 0.0;
    double d_max_ = 0.0;
    double height_mm_ = 0.0;
    double k_ = 4.0;
    // Precomputed: t = (x − x0) · scale, then the kind's shaping.
    float x0_ = 0.0f;
    float scale_ = 0.0f;
    float log_norm_ = 1.0f;  // 1 / ln(1 + k)
    bool flat_ = true;
};

}  // namespace videt::relief
