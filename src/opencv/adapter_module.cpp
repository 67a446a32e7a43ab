// The entry of the module videt-opencv.so (adapter_module.hpp): the adapter's functions for the
// `videt` command.
#include "opencv/adapter_module.hpp"

#include "videt/opencv/video_sources.hpp"

extern "C" __attribute__((visibility("default"))) const videt::opencv::OpenCvAdapter* videt_opencv_adapter() {
    static const videt::opencv::OpenCvAdapter adapter{VIDET_VERSION, sizeof(videt::opencv::OpenCvAdapter),
                                                      &videt::opencv::open_video_source,
                                                      &videt::opencv::calibrate_stereo};
    return &adapter;
}
