#pragma once
// Undistortion and rectification of a calibrated pair (calibration.hpp): for each pixel of the
// rectified image, where to sample the camera's raw image — the map OpenCV's
// initUndistortRectifyMap computes, from K, D, R and P — and a fixed-point bilinear remap that
// applies it. Maps are built once per calibration; remapping allocates nothing once the output
// has its size.
//
// Rectified pixel (u, v) → ray (x, y, 1) ∝ R^T · P₃ₓ₃⁻¹ · (u, v, 1) in the camera's frame →
// distorted (x', y') by the rational model → raw pixel (fx x' + s y' + cx, fy y' + cy).
#include <cstdint>
#include <string>
#include <vector>

#include "videt/calibration/calibration.hpp"
#include "videt/image.hpp"

namespace videt::calibration {

// Source coordinates (px, in the raw image) of every pixel of a width x height rectified image.
struct RectifyMap {
    int width = 0, height = 0;
    std::vector<float> source_x, source_y;  // row-major, width · height each
};
RectifyMap undistort_rectify_map(const CameraModel& camera, const Mat3& rectify, const Mat34& projection, int width,
                                 int height);

// A RectifyMap in fixed point for a source of a given size: each output pixel keeps the offset
// of its top-left source pixel and its weights in 1/256 px. An output pixel whose sample falls
// outside the source is 0 (black).
class RemapTable {
public:
    RemapTable() = default;
    RemapTable(const RectifyMap& map, int source_width, int source_height);

    int width() const { return width_; }
    int height() const { return height_; }
    int source_width() const { return source_width_; }
    int source_height() const { return source_height_; }
    // Share of output pixels that sample inside the source.
    double valid_share() const;

    // Remaps `source` (source_width x source_height, 1 or 3 channels) into `out` (width x height,
    // as many channels), reusing out's storage. Throws videt::Error naming `what` on another size.
    void apply(const ImageU8& source, ImageU8& out, const std::string& what) const;

private:
    struct Tap {
        std::int32_t offset;  // source pixel index of the top-left neighbour
        std::uint16_t wx, wy;  // weights of the right and lower neighbours, 0..256
    };
    int width_ = 0, height_ = 0, source_width_ = 0, source_height_ = 0;
    std::vector<Tap> taps_;
    std::vector<std::int32_t> outside_;  // the output pixels whose sample is outside the source
};

// Both views of a calibrated pair, rectified: built once from a calibration (both maps), then
// rectify() per frame. Thread-safe for concurrent rectify() calls on different outputs.
class StereoRectifier {
public:
    // `what` names the calibration in errors (its file).
    StereoRectifier(const StereoCalibration& calibration, std::string what);

    int width() const { return left_.width(); }
    int height() const { return left_.height(); }
    // Rectifies a raw pair (1 or 3 channels each) into the outputs, reusing their storage.
    // Throws videt::Error naming the calibration when a view is not the calibrated size.
    void rectify(const ImageU8& left, const ImageU8& right, ImageU8& left_out, ImageU8& right_out) const;
    const RemapTable& left_table() const { return left_; }
    const RemapTable& right_table() const { return right_; }

private:
    std::string what_;
    RemapTable left_, right_;
};

}  // namespace videt::calibration
