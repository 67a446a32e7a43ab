#pragma once
// The OpenCV adapter's stereo sources (library videt_opencv, built only with OpenCV; the core
// library never links OpenCV): side-by-side and line-interlaced video files (sbs:FILE,
// interlaced:FILE for anything that is not a still image) and live cameras through
// cv::VideoCapture (camera:N — one side-by-side camera; camera:N,M — a pair, grabbed together).
// Call register_opencv_sources() once; open_source() then opens these kinds too.
namespace videt::opencv {

void register_opencv_sources();

}  // namespace videt::opencv
