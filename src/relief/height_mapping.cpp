#include "videt/relief/height_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "videt/error.hpp"

namespace videt::relief {

const char* to_string(HeightMapKind kind) {
    switch (kind) {
        case HeightMapKind::linear: return "linear";
        case HeightMapKind::depth: return "depth";
        case HeightMapKind::compressed: return "compressed";
    }
    return "linear";
}

HeightMapKind parse_height_map_kind(const std::string& text, const std::string& option) {
    if (text == "linear") return HeightMapKind::linear;
    if (text == "depth") return HeightMapKind::depth;
    if (text == "compressed") return HeightMapKind::compressed;
    throw ParameterError(option, "unknown height mapping '" + text + "' (expected linear, depth or compressed)");
}

HeightCurve::HeightCurve(HeightMapKind kind, double disparity_min_px, double disparity_max_px,
                         double height_mm, double compression)
    : kind_(kind), d_min_(disparity_min_px), d_max_(disparity_max_px), height_mm_(height_mm),
      k_(compression) {
    if (kind_ == HeightMapKind::depth) {
        // t = (x − x0) · scale with x = −1/d, which is linear in depth z = f·B/d.
        flat_ = !(d_min_ > 0.0 && d_max_ > d_min_);
        if (!flat_) {
            x0_ = static_cast<float>(-1.0 / d_min_);
            scale_ = static_cast<float>(1.0 / (1.0 / d_min_ - 1.0 / d_max_));
        }
    } else {
        flat_ = !(d_max_ > d_min_);
        if (!flat_) {
            x0_ = static_cast<float>(d_min_);
            scale_ = static_cast<float>(1.0 / (d_max_ - d_min_));
        }
    }
    if (kind_ == HeightMapKind::compressed) log_norm_ = static_cast<float>(1.0 / std::log1p(k_));
}

}  // namespace videt::relief
