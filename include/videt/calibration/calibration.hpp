#pragma once
// StereoCalibration: what `videt calibrate` measured of a camera pair, as CALIB.json holds it —
// each camera's pinhole matrix and lens distortion, the pose of the right camera seen from the
// left, and the rectification that puts corresponding points on the same row (R1, R2, P1, P2,
// Q, as OpenCV's stereoRectify defines them), with the quality of the fit.
//
// Frames and units: camera frames x right, y down, z forward; lengths in mm (the board's square
// size sets the unit), image coordinates in px with (0, 0) the centre of the top-left pixel.
// Distortion is OpenCV's rational model: x' = x·(1 + k1 r² + k2 r⁴ + k3 r⁶)/(1 + k4 r² + k5 r⁴ +
// k6 r⁶) + 2 p1 x y + p2 (r² + 2 x²), y' likewise with p1 and p2 swapped. The rectified pair is
// horizontal: the right rectified camera sits baseline_mm() to the right of the left one.
//
// The reader refuses, with one line naming the file and the key, a file that is not a
// calibration: bad JSON, a missing or non-numeric entry, a non-finite number, an image size out
// of range, a camera matrix whose focal length is not positive, a rectification that is not
// horizontal or has no baseline.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "videt/image.hpp"

namespace videt::calibration {

using Mat3 = std::array<double, 9>;    // row-major 3 x 3
using Mat34 = std::array<double, 12>;  // row-major 3 x 4
using Mat4 = std::array<double, 16>;   // row-major 4 x 4

inline constexpr Mat3 kIdentity3 = {1, 0, 0, 0, 1, 0, 0, 0, 1};

// One camera: pinhole matrix [fx s cx; 0 fy cy; 0 0 1] (px) and distortion k1 k2 p1 p2 k3 k4 k5
// k6 (OpenCV's order; a file with 4 or 5 coefficients leaves the rest zero).
struct CameraModel {
    Mat3 camera_matrix = kIdentity3;
    std::array<double, 8> distortion{};
};

// The chessboard the views showed: inner corners per row (columns) and per column (rows).
struct Board {
    int columns = 9, rows = 6;
    double square_mm = 25.0;
};

struct ViewError {
    std::string left, right;  // the pair's files
    double error_px = 0.0;    // RMS reprojection error of the view's corners, both cameras
};

struct RejectedView {
    std::string left, right, reason;
};

struct StereoCalibration {
    int image_width = 0, image_height = 0;  // px, of each view
    Board board;
    CameraModel left, right;
    Mat3 rotation = kIdentity3;                 // R: a point in left-camera coordinates → right-camera
    std::array<double, 3> translation_mm{};     // T: X_right = R · X_left + T
    Mat3 rectify_left = kIdentity3, rectify_right = kIdentity3;  // R1, R2: camera → rectified frame
    Mat34 projection_left{}, projection_right{};                 // P1, P2: rectified frame → rectified image
    Mat4 disparity_to_depth{};                                   // Q
    double rms_px = 0.0;                        // stereo RMS reprojection error over every view
    double rectified_row_offset_px = 0.0;       // mean |y_left − y_right| of the corners once rectified
    std::vector<ViewError> views;
    std::vector<RejectedView> rejected;

    double focal_px() const { return projection_left[0]; }          // of the rectified pair
    double baseline_mm() const { return -projection_right[3] / projection_right[0]; }
    double focal_baseline_px_mm() const { return focal_px() * baseline_mm(); }
    // cx of the left rectified camera minus that of the right one (0 when rectified with
    // zero disparity at infinity): d = f·B / Z + disparity_offset_px().
    double disparity_offset_px() const { return projection_left[2] - projection_right[2]; }

    // Throws videt::Error "WHAT: KEY: problem" on a value the rectification cannot use.
    void validate(const std::string& what) const;
};

// Reads CALIB.json (at most 4 MiB); throws videt::Error naming the file and the key.
StereoCalibration read_calibration(const std::string& path);
// Writes it (through a temporary file renamed into place); validates first.
void write_calibration(const std::string& path, const StereoCalibration& calibration);
// The JSON text write_calibration writes.
std::string calibration_json(const StereoCalibration& calibration);

// Throws videt::Error naming `what` (the calibration file) unless the calibration is for
// width x height images.
void check_image_size(const StereoCalibration& calibration, int width, int height, const std::string& what);

// Depth (mm, along the rectified optical axis) of each pixel of a rectified left-referenced
// disparity map: Z = f·B / (d − disparity_offset_px()); +inf where the disparity is not finite or
// not beyond the offset. Reuses `depth_mm`'s storage.
void depth_from_disparity(const ImageF32& disparity_px, const StereoCalibration& calibration, ImageF32& depth_mm);

}  // namespace videt::calibration
