#pragma once
// The OpenCV adapter's stereo sources (library videt_opencv, built only with OpenCV; the core
// library never links OpenCV): side-by-side and line-interlaced video files (sbs:FILE,
// interlaced:FILE for anything that is not a still image) and live cameras through
// cv::VideoCapture (camera:N — one side-by-side camera; camera:N,M — a pair, grabbed together).
// Call register_opencv_sources() once; pipeline::open_source() then opens these kinds too.
#include <memory>
#include <string>

#include "videt/pipeline/source.hpp"

namespace videt::opencv {

void register_opencv_sources();

// The opener register_opencv_sources() registers (a pipeline::SourceOpener): a started source
// for kind sbs, interlaced or camera, null for any other kind. Throws videt::Error naming the
// file when the video cannot be opened, videt::ParameterError naming `source` for a camera that
// is not there.
std::unique_ptr<pipeline::StereoSource> open_video_source(const pipeline::SourceSpec& spec,
                                                          const pipeline::SourceOptions& options);

}  // namespace videt::opencv
