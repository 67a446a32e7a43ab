#pragma once
// The real-time pipeline (the VIDET paper's §4; docs/architecture.md): capture → VSA →
// bas-relief model on the video side; the haptic loop (1 kHz) on its own thread renders the
// latest relief, published through a lock-free LatestValue — the loop never waits for vision,
// never allocates and keeps every wire tension in its limits (the HapticController's safety and
// tension distribution).
//
// Real time: a capture thread paces the source (or waits for a live camera) and hands the latest
// frame on — a frame that VSA had no time for is replaced by the next one and counted as dropped;
// a video thread runs VSA, rebuilds the relief into a free slot and tells every relief sink
// (relief_sink.hpp: the haptic side, the viewer, any attached) without waiting for one; the haptic thread runs the
// HapticLoop (haptic_loop.hpp: absolute deadlines, sleep then spin) and each period one tick of
// the haptic session (haptics/session/haptic_session.hpp) — by default the simulated wire device
// with the virtual user's finger, advanced in step with the ticks. The calling thread drains the
// trace to disk, rewrites the metrics and draws the status line.
//
// Simulated: one thread on a stepping clock — frame k is captured at k / rate and its relief is
// in place for the first haptic tick at or after that time (and told to every sink); the same
// code renders it. Nothing depends on the wall clock: deterministic for a seed.
//
// A run is PipelineSettings (plain data: what it is) and PipelineAttachments (what it is
// connected to: a real device, sinks, a viewer, steering, a status stream, a stop flag).
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "videt/haptics/control/haptic_controller.hpp"
#include "videt/haptics/device/wire_device.hpp"
#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/session/haptic_session.hpp"
#include "videt/haptics/session/trace.hpp"
#include "videt/haptics/user/virtual_user.hpp"
#include "videt/haptics/user/steering.hpp"
#include "videt/pipeline/live_view.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/pipeline/relief_sink.hpp"
#include "videt/pipeline/source.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/stereo/params.hpp"

namespace videt::pipeline {

enum class ClockMode { real_time, simulated };

// What a run is: plain data, compared and printed whole (every field, nested ones included).
struct PipelineSettings {
    ClockMode clock = ClockMode::real_time;
    double seconds = 10.0;           // run length (wall or simulated), in (0, haptics::kMaxSessionSeconds];
                                     // the run also ends with the source
    stereo::StereoParams stereo;     // max_disparity also fixes the relief's height range
    int stereo_threads = 1;          // VSA pool; 1 leaves a core to the haptic thread
    relief::ReliefParams relief;     // the height range is fixed to the stereo range (video: stable heights)
    // The simulated device's description (or the real one's); the built-in three-wire device by
    // default, as `videt run`'s.
    haptics::WireDeviceConfig device = haptics::default_device_config("three-wire");
    haptics::RenderParams render;
    haptics::VirtualUserParams user;
    // The virtual user's path (haptics::ExplorationPath::parse): "row:F" (a line across the
    // model at fraction F of the image height from the top, there and back), "raster",
    // "line:X0,Y0,X1,Y1" (mm) or a file of points.
    std::string path = "row:0.42";
    double margin_mm = 5.0;          // the path's inset from the model's border
    std::uint64_t seed = 1;          // sensor noise of the simulated device

    // Recording into a folder: disparity/frame_NNNNNN.pfm (every record_every-th frame; 0: none),
    // frames.csv, trace.csv (haptics/session/trace.hpp), metrics.json — each flushed or
    // renamed into place as it goes.
    std::string record_dir;
    int record_every = 1;
    // Real time: pin the haptic thread to the last CPU (the video threads to the others) and ask
    // for SCHED_FIFO; both are best effort (reported in the metrics).
    bool pin_threads = true;
    bool realtime_priority = true;
    // The haptic thread sleeps until this long before each deadline, then spins to it (s); at
    // most 90% of the control period, so that a SCHED_FIFO thread stays under the kernel's
    // real-time throttling budget (950 ms per second). Waking from a sleep is what is late on a
    // busy or virtual machine; spinning most of the period hides it (docs/realtime.md), at the
    // cost of that share of one CPU.
    double haptic_spin_s = 850e-6;
    int plot_every_ticks = 2;        // keep one trace row in this many for plots (more for long runs)

    // Every field as JSON (nested structs as objects, enums by name).
    std::string to_json(int indent = 2) const;
    // Equal when every field is: two settings that print the same (to_json) are equal.
    bool operator==(const PipelineSettings& other) const;
};

// What a run is attached to, none of it owned: devices, sinks, views, the stop flag.
struct PipelineAttachments {
    // A real device (its driver) instead of the simulated device and virtual user. Real clock
    // only. When it is lost, its emergency stop trips or it faults, the run ends (end_reason
    // "device_lost", "emergency_stop" or "device_fault"), its recording complete up to there.
    haptics::WireDevice* hardware = nullptr;
    // Told every relief after the haptic side, in this order (relief_sink.hpp); null entries
    // are refused.
    std::vector<ReliefSink*> sinks;
    // A live viewer (live_view.hpp): a sink told every relief (after `sinks`), and the haptic
    // state and the metrics as the run goes; null: none.
    LiveView* view = nullptr;
    // Steering of the virtual user's hand from outside (the viewer), read by the haptic loop
    // every tick; null: none.
    haptics::SteeringInput* steering = nullptr;
    std::FILE* status = nullptr;               // live status line (a terminal), null: none
    const std::atomic<bool>* stop = nullptr;   // set (by a signal handler) to end the run early
};

// The virtual user's finger starts this far above the relief's top, mm.
inline constexpr double kStartAboveReliefMm = 10.0;

// The relief parameters of a live run: the height range fixed to the stereo search range, so
// that heights stay stable from frame to frame.
relief::ReliefParams video_relief_params(const PipelineSettings& settings);
// The virtual user's path (settings.path, margin_mm) over the relief that settings make of a
// width × height source, as run_pipeline makes it — and as a device emulator's virtual user
// follows it on the device side of a serial line. Throws videt::ParameterError naming
// PipelineSettings::path for a path it cannot read.
haptics::ExplorationPath exploration_path(const PipelineSettings& settings, int width, int height);
// Refuses (videt::ParameterError) a path that leaves settings.device's workspace, or a relief
// and the finger's start above it that do not fit under the workspace's top.
void check_exploration_path(const PipelineSettings& settings, const haptics::ExplorationPath& path);

struct PipelineResult {
    PipelineMetrics metrics;
    ImageU8 last_left;                 // the last frame VSA took, left view
    ImageF32 last_disparity;           // its dense disparity, px
    ImageF32 last_ground_truth;        // its exact disparity when the source knows it
    std::shared_ptr<const relief::ReliefModel> last_relief;  // its relief model
    std::vector<haptics::TraceRow> history;  // the rows kept for plots (HapticSession::history)
};

// Runs the pipeline on `source` until settings.seconds pass, the source ends, stop is set or an
// error happens (recorded in metrics.end_reason / error; recordings are complete up to there).
// Throws videt::ParameterError (naming PipelineSettings::field or PipelineAttachments::field)
// before starting for a bad setting or attachment, videt::Error for a record folder it cannot
// create.
PipelineResult run_pipeline(StereoSource& source, const PipelineSettings& settings,
                            const PipelineAttachments& attachments = {});

}  // namespace videt::pipeline
