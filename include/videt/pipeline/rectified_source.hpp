#pragma once
// A source whose frames are rectified with a stereo calibration before anyone sees them: it
// wraps any other source (files, video, cameras), undistorts and rectifies each raw pair with
// the calibration's maps (built once, calibration/rectify.hpp) into the frame's own storage, so
// that after the first frame no frame allocates. Ground truth a raw source may carry is dropped
// (it belongs to the raw views). The calibration must be for the source's view size.
#include <memory>
#include <string>

#include "videt/calibration/calibration.hpp"
#include "videt/pipeline/source.hpp"

namespace videt::pipeline {

// Throws videt::Error naming `calibration_file` when the calibration is not for the source's size.
std::unique_ptr<StereoSource> rectified_source(std::unique_ptr<StereoSource> raw,
                                               const calibration::StereoCalibration& calibration,
                                               const std::string& calibration_file);

}  // namespace videt::pipeline
