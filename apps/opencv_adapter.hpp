#pragma once
// The `videt` command's OpenCV adapter, loaded on first use from the module videt-opencv.so
// (src/opencv/adapter_module.hpp): only `videt calibrate` and the video and camera sources
// (sbs:, interlaced: for videos, camera:) load it, so every other command starts without
// OpenCV's libraries.
//
// Where the module is looked for: $VIDET_OPENCV_ADAPTER (the file) when set; else
// lib/videt/videt-opencv.so beside the program (the build tree), then the installed place
// (<prefix>/<libdir>/videt, found from <prefix>/<bindir>); the first of those that has one,
// else the installed one (and its name in the error).
#include "opencv/adapter_module.hpp"

namespace videt::cli {

// The adapter's functions, loading the module on the first call. Throws videt::Error naming the
// module's file when it is missing, cannot be loaded, or comes from another videt build.
const opencv::OpenCvAdapter& opencv_adapter();

// Registers (pipeline::register_source_opener) an opener that loads the adapter only when a
// source of kind sbs, interlaced (a video) or camera is opened.
void register_opencv_sources_on_demand();

}  // namespace videt::cli
