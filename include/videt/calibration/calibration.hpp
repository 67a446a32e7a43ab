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
// The reader (and validate(), which write_calibration and StereoRectifier call too) refuses,
// with one line "FILE: KEY: problem (value)", a file that is not a calibration or makes no
// physical sense (docs/cameras.md "What a calibration must satisfy"):
//  - bad JSON, a missing or non-numeric entry, a non-finite number, an image size out of range;
//  - a camera matrix that is not [fx s cx; 0 fy cy; 0 0 1], whose field of view 2·atan(side / 2f)
//    is outside [kMinFieldOfViewDeg, kMaxFieldOfViewDeg] across or down the image, whose pixels'
//    aspect fy / fx is outside [1/2, 2], or whose principal point is outside the image;
//  - a lens distortion that is not one-to-one over the image (along rays from the principal point
//    out to the image's border the map must keep its orientation, its Jacobian's determinant
//    positive — for a radial lens, the distorted radius growing strictly), or that changes the
//    scale at the border more than kMaxDistortionScale times either way (an 80° equidistant
//    fisheye is 1/4);
//  - R, R1 or R2 not a rotation: |RᵀR − I| and |det R − 1| within kRotationTolerance entrywise;
//    R2·R ≠ R1 (the rectification is not of this pair) or R2·T not along the rectified x axis;
//  - |T| outside [kMinBaselineMm, kMaxBaselineMm], or the rectified baseline not |T|;
//  - P1, P2 not a horizontal rectified pair [f 0 cx 0; 0 f cy 0; 0 0 1 0] and
//    [f 0 cx' −f·B; 0 f cy 0; 0 0 1 0] (the same f, cy) with B > 0 and a field of view as above;
//  - Q not the disparity-to-depth matrix of P1, P2;
//  - a rectified view of which less than kMinRectifiedCoverage samples the raw image.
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

// The sense checks' limits (validate(); docs/cameras.md gives the reasons).
// A field of view below 1° is f > 57 px per px of image (a long telephoto no stereo rig near a
// person uses); above 170° a pinhole projection, tan(85°) = 11.4 focal lengths off axis, no
// longer describes a lens.
inline constexpr double kMinFieldOfViewDeg = 1.0, kMaxFieldOfViewDeg = 170.0;
// Rotations: 1e-4 is the most a ray turns (rad) through a shear or scale that large: at 320 px
// off axis with f = 500 px it moves a rectified pixel by less than 0.1 px (0.3 px of row offset is
// "good", docs/cameras.md); files written by OpenCV are exact to 1e-15.
inline constexpr double kRotationTolerance = 1e-4;
// The rectification's R2·R against R1, and R2·T's direction: 1e-3 rad.
inline constexpr double kPoseTolerance = 1e-3;
// |T|: 0.1 mm (a baseline of a tenth of a millimetre is a zero, or lengths not in mm) to 100 m.
inline constexpr double kMinBaselineMm = 0.1, kMaxBaselineMm = 1e5;
// The largest factor by which the distortion may change a ray's distance from the axis at the
// image's border, either way.
inline constexpr double kMaxDistortionScale = 4.0;
// The least share of a rectified view that must sample the raw image.
inline constexpr double kMinRectifiedCoverage = 0.2;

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
    // The disparity (px, rectified) of a point at depth z_mm: f·B / Z + disparity_offset_px().
    double disparity_at_depth_px(double z_mm) const { return focal_baseline_px_mm() / z_mm + disparity_offset_px(); }
    // The depth (mm) whose disparity is d_px (+inf at or below the offset).
    double depth_at_disparity_mm(double d_px) const;
    // The StereoParams::max_disparity that searches down to depth nearest_mm: its disparity
    // rounded up, plus one level, so that a point there has its best match inside the range
    // (its sub-pixel fit has both neighbours, and it does not count as at the range's last
    // disparity: stereo/matcher.hpp). Throws videt::Error naming `option` unless nearest_mm is a
    // positive finite depth; the result may exceed what the matcher takes (its caller checks).
    long long max_disparity_for_depth(double nearest_mm, const std::string& option) const;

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
