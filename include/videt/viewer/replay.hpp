#pragma once
// Replay in the live viewer (`videt view`): a recording made by `videt run --record` or
// `videt demo` (frames.csv, disparity/frame_NNNNNN.pfm, trace.csv, metrics.json), or an
// exploration trace from `videt explore` with the model it explored, played to a LiveViewer in
// replay mode at the recording's own speed — seek, play and pause from the pages.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/session/trace.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/viewer/live_viewer.hpp"

namespace videt::viewer {

struct Recording {
    struct Frame {
        std::int64_t index = 0;
        double capture_s = 0.0;
        std::string disparity_path;  // its PFM (only frames that were recorded)
    };
    std::vector<Frame> frames;
    std::vector<haptics::TraceRow> trace;
    bool steered_recorded = true;  // the trace has the steered column (older ones do not: never steered)
    int wires = 0;
    double duration_s = 0.0;
    int max_disparity_px = 63;
    std::string metrics_json;                            // the recording's metrics.json, compact ("" if none)
    std::shared_ptr<const relief::ReliefModel> model;    // an exploration's model (no frames)
    haptics::WireDeviceConfig device;

    // A recording folder, or a trace CSV with `model_path` (a relief PLY or disparity map).
    // `device`: a built-in name or JSON file; empty: the built-in device with the trace's wire
    // count. Throws videt::Error naming the file and the problem.
    static Recording load(const std::string& path, const std::string& model_path, const std::string& device);
};

// Reads a trace CSV written by TraceCsvWriter (haptics/session/trace.hpp); throws videt::Error
// naming the file and line on anything else. A trace without the steered column (written before
// it existed) reads as never steered; *steered_recorded says whether it had the column.
std::vector<haptics::TraceRow> read_trace_csv(const std::string& path, int& wires, bool* steered_recorded = nullptr);

// Plays `recording` to `viewer` until `stop` is set or `seconds` of wall time pass (0: no limit);
// starts playing from the beginning, pauses at the end; when it stops, tells the pages
// (LiveViewer::replay_ended).
void play_recording(const Recording& recording, LiveViewer& viewer, const std::atomic<bool>* stop, double seconds);

}  // namespace videt::viewer
