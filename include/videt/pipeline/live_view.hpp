#pragma once
// LiveView: what a running pipeline tells a live viewer (videt/viewer/live_viewer.hpp serves it
// to web pages) — every stereo frame with its relief, the haptic state decimated to about 60 Hz,
// the live metrics. The pipeline calls it from its own threads, so every call copies what it
// needs and returns at once: it never blocks, and the viewer does its work on threads of its own.
#include <cstdint>

#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/session/trace.hpp"
#include "videt/image.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::pipeline {

// One frame as the video side finished it (everything valid only during the call).
struct LiveFrame {
    std::int64_t index = 0;
    double capture_s = 0.0;              // the run's clock, s from its start
    const ImageU8* left = nullptr;       // 8-bit gray; null when there is no image (replay)
    const ImageF32* disparity = nullptr; // px; +inf / NaN: none
    const relief::ReliefModel* relief = nullptr;
    float max_disparity_px = 0.0f;       // the stereo search range's top, px
};

// What the run is, before it starts.
struct LiveRunInfo {
    const haptics::WireDeviceConfig* device = nullptr;
    double relief_width_mm = 0.0, relief_height_mm = 0.0;
    double duration_s = 0.0;             // planned length, s
    bool simulated_user = true;          // a virtual user (steerable); false: a real device
};

class LiveView {
public:
    virtual ~LiveView() = default;
    virtual void begin(const LiveRunInfo& run) = 0;     // the calling thread, before the run
    virtual void frame(const LiveFrame& frame) = 0;     // the video thread, after the relief is published
    virtual void haptic(const haptics::TraceRow& row) = 0;  // the calling thread, in order, ~60 Hz
    virtual void metrics(const PipelineMetrics& live) = 0;  // the calling thread, ~4 Hz
    virtual void end(const PipelineMetrics& final_metrics) = 0;  // the calling thread, after the run
};

// One haptic row in this many goes to LiveView::haptic (1 kHz → 62.5 Hz).
inline constexpr int kLiveViewTickStride = 16;

}  // namespace videt::pipeline
