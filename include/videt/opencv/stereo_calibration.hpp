#pragma once
// Stereo calibration from chessboard views (library videt_opencv: OpenCV finds the corners,
// calibrates and rectifies; the result is the core's StereoCalibration, calibration.hpp).
//
// Each pair of views is searched for the board's inner corners (refined to sub-pixel by
// cornerSubPix); a pair where either view lacks the board is rejected with the reason. Both
// cameras and the pair are calibrated together by stereoCalibrate with the flags of OpenCV's
// stereo_calib sample (fixed aspect ratio, no tangential distortion, the same focal length for
// both cameras, the rational model with k3..k5 fixed; intrinsics started from
// initCameraMatrix2D), then rectified by stereoRectify (zero disparity at infinity, `alpha`).
#include <string>
#include <vector>

#include "videt/calibration/calibration.hpp"
#include "videt/image.hpp"

namespace videt::opencv {

struct CalibrationOptions {
    calibration::Board board;
    int min_views = 6;   // pairs with the board in both views needed, at least 3
    // stereoRectify's free scaling: 0 keeps only pixels both cameras saw (no black border),
    // 1 keeps every pixel of the raw views.
    double alpha = 0.0;
};

struct CalibrationQuality {
    double coverage_left = 0.0, coverage_right = 0.0;  // share of a 8 x 6 grid of cells with a corner
    std::vector<std::string> sides_missed;             // image borders no corner came near (left image)
    std::vector<std::string> warnings;                 // one line each: few views, centre only, large error
    // Each camera calibrated alone (calibrateCamera, the same model, its own focal length): a
    // camera much worse than the other is the one to look at (focus, a dirty lens, motion).
    double rms_left_alone_px = 0.0, rms_right_alone_px = 0.0;
};

struct CalibrationRun {
    calibration::StereoCalibration calibration;  // views: the pairs used, each with its error
    CalibrationQuality quality;
    ImageU8 coverage;  // RGB, 2W x H: every used board's outline and corners on each view
};

// Throws videt::Error: left and right counts that differ, an image that cannot be read or whose
// size differs from the first left view (both named), too few pairs with a board (each pair
// without one named), a calibration that fails.
CalibrationRun calibrate_stereo(const std::vector<std::string>& left_files, const std::vector<std::string>& right_files,
                                const CalibrationOptions& options);

}  // namespace videt::opencv
