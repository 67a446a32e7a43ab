#pragma once
// The OpenCV adapter as a module the `videt` command loads on first use (videt-opencv.so, built
// beside it from the same sources as the library videt_opencv). The command links neither
// OpenCV nor the adapter: OpenCV's video and image libraries pull in about 240 shared libraries
// (FFmpeg, GStreamer, GDAL and theirs), which took 0.2-0.3 s at every start of the command,
// also where no video, camera or calibration is asked for. The command exports the core
// library's symbols the module uses (apps/CMakeLists.txt), so both share one copy of the core.
//
// The module's one C entry, kOpenCvAdapterEntry, returns the adapter's functions. Command and
// module come from one build: `videt_version` and `size` must match the command's own.
#include <cstddef>
#include <string>
#include <vector>

#include "videt/opencv/stereo_calibration.hpp"
#include "videt/pipeline/source.hpp"

namespace videt::opencv {

struct OpenCvAdapter {
    const char* videt_version;  // VIDET_VERSION of the build the module comes from
    std::size_t size;           // sizeof(OpenCvAdapter) there
    pipeline::SourceOpener open_video_source;  // video_sources.hpp
    CalibrationRun (*calibrate_stereo)(const std::vector<std::string>& left_files,
                                       const std::vector<std::string>& right_files,
                                       const CalibrationOptions& options);  // stereo_calibration.hpp
};

using OpenCvAdapterEntry = const OpenCvAdapter* (*)();
inline constexpr const char* kOpenCvAdapterEntry = "videt_opencv_adapter";
inline constexpr const char* kOpenCvAdapterFile = "videt-opencv.so";

}  // namespace videt::opencv
