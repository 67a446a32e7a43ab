#pragma once
// ReliefSink: a consumer of the reliefs a pipeline run makes — the live viewer, a recorder, a pin
// display, a study controller. The pipeline tells every sink each relief with its frame, and
// never lets one hold up the video thread (docs/realtime.md):
//  - real clock, SinkDelivery::own_thread (the default): the video thread copies the relief
//    into the sink's latest-wins slot (realtime::LatestValue) and goes on; a thread of the
//    sink's own calls relief() with it. A relief replaced before that thread took it is never
//    seen: counted as dropped (ReliefMetrics::sinks). The sink may take as long as it likes.
//  - SinkDelivery::at_once: relief() is called on the video thread and must return at once (the
//    sink copies what it needs into a latest-wins slot of its own, and counts what it drops
//    there: reliefs_dropped()).
//  - simulated clock: every sink is told every relief, in order, on the run's one thread (no
//    drops: the simulated clock waits for it).
// The haptic side is the first sink of every run (named "haptic"; its slot is read by the 1 kHz loop).
#include <cstdint>
#include <string>

#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/image.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::pipeline {

// One relief with the frame it came from (everything valid only during the call).
struct ReliefFrame {
    std::int64_t index = 0;
    double capture_s = 0.0;              // the run's clock, s from its start
    const ImageU8* left = nullptr;       // 8-bit gray; null when there is no image (replay)
    const ImageF32* disparity = nullptr; // px; +inf / NaN: none
    const relief::ReliefModel* relief = nullptr;
    float max_disparity_px = 0.0f;       // the stereo search range's top, px
};

// What the run is, before it starts.
struct RunInfo {
    const haptics::WireDeviceConfig* device = nullptr;
    double relief_width_mm = 0.0, relief_height_mm = 0.0;
    double duration_s = 0.0;             // planned length, s
    bool simulated_user = true;          // a virtual user (steerable); false: a real device
};

enum class SinkDelivery { own_thread, at_once };

class ReliefSink {
public:
    virtual ~ReliefSink() = default;
    // Its name in the metrics (ReliefMetrics::sinks).
    virtual std::string name() const = 0;
    virtual SinkDelivery delivery() const { return SinkDelivery::own_thread; }
    virtual void begin(const RunInfo& run) { (void)run; }  // the calling thread, before the run
    // Each relief, as delivery() says. An exception ends the run (end_reason "error").
    virtual void relief(const ReliefFrame& frame) = 0;
    // The calling thread, after the run (the last relief told; the metrics final).
    virtual void end(const PipelineMetrics& final_metrics) { (void)final_metrics; }
    // An at_once sink: the reliefs it was told but replaced in its own slot before it used them.
    virtual std::int64_t reliefs_dropped() const { return 0; }
};

}  // namespace videt::pipeline
