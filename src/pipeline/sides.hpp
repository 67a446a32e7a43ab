#pragma once
// The two sides of the pipeline, the same for both clocks (private to src/pipeline):
//  - VideoSide: VSA on a captured frame, the relief rebuilt into the free slot and published to
//    the haptic side (latest wins), the other relief sinks told, recording, video statistics;
//  - HapticSide: the haptic session, adopting the newest published relief at the start of a
//    tick (the latency from capture to that tick), haptic statistics.
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "pipeline/recorder.hpp"
#include "pipeline/relief_sinks.hpp"
#include "videt/haptics/contact/relief_surface.hpp"
#include "videt/haptics/session/haptic_session.hpp"
#include "videt/realtime/latest_value.hpp"
#include "videt/pipeline/metrics.hpp"
#include "videt/pipeline/pipeline.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/thread_pool.hpp"

namespace videt::pipeline {

// A relief published to the haptic side: the model, its haptic surface (built once per slot and
// kept: rebuilding the model in place keeps the surface valid), and where it came from.
struct ReliefSlot {
    std::shared_ptr<relief::ReliefModel> model;
    std::unique_ptr<haptics::ReliefSurface> surface;
    double capture_s = 0.0;
    std::int64_t frame = -1;
    static ReliefSlot make();
};

struct FrameSlot {
    StereoFrame frame;
    double capture_s = 0.0;  // clock time when the source delivered it
};

// Clock time in s (CLOCK_MONOTONIC), for the video side's stage times and the capture pacing.
double clock_now_s();

class VideoSide {
public:
    // `sinks` (null: none) are told every relief after the haptic side's slot.
    VideoSide(const PipelineSettings& s, int width, int height, realtime::LatestValue<ReliefSlot>& reliefs,
              ReliefSinks* sinks, Recorder* recorder, double clock_origin_s);
    void process(const FrameSlot& f);
    void fill(StereoMetrics& m) const;
    void fill(ReliefMetrics& m) const;
    const stereo::StereoResult& result() const { return result_; }
    std::int64_t frames() const { return frames_shared_.load(std::memory_order_relaxed); }  // any thread

private:
    ThreadPool pool_;
    stereo::StereoMatcher matcher_;
    stereo::StereoResult result_;
    relief::ReliefParams relief_params_;
    realtime::LatestValue<ReliefSlot>& reliefs_;
    ReliefSinks* sinks_;
    Recorder* recorder_;
    int record_every_;
    double origin_s_;
    int max_disparity_px_, stereo_threads_;
    std::int64_t frames_ = 0, reliefs_unused_ = 0, scored_ = 0;
    std::int64_t matched_pixels_ = 0, at_last_disparity_pixels_ = 0, saturated_frames_ = 0;
    std::vector<double> stereo_ms_;
    double relief_ms_sum_ = 0.0, relief_ms_max_ = 0.0, bad_sum_ = 0.0;
    double after_relief_ms_sum_ = 0.0, after_relief_ms_max_ = 0.0;
    double first_capture_s_ = 0.0, last_capture_s_ = 0.0;
    std::atomic<std::int64_t> frames_shared_{0};  // frames_, for other threads
};

class HapticSide {
public:
    // `path` is the virtual user's (simulated device); `planned_ticks` sizes the plot history.
    // A real device (a.hardware) instead of the simulated one; steered by a.steering.
    HapticSide(const PipelineSettings& s, const PipelineAttachments& a, realtime::LatestValue<ReliefSlot>& reliefs,
               const haptics::ExplorationPath& path, std::int64_t planned_ticks);
    // One tick at clock time clock_s (for the latency of a newly adopted relief). No allocation.
    void tick(double clock_s, haptics::TraceRow& row);
    void fill(HapticLoopMetrics& m) const;

    std::int64_t ticks() const { return session_->ticks_so_far(); }  // any thread
    double last_force_n() const { return session_->last_force_n(); }
    double last_latency_ms() const { return last_latency_ms_.load(std::memory_order_relaxed); }
    std::int64_t reliefs_taken() const { return latency_ms_.count(); }  // once the loop has ended
    const haptics::HapticSession& session() const { return *session_; }

private:
    std::unique_ptr<haptics::HapticSession> session_;
    realtime::LatestValue<ReliefSlot>& reliefs_;
    haptics::SteeringInput* steering_;
    realtime::FixedHistogram latency_ms_;
    std::atomic<double> last_latency_ms_{0.0};
};

// What a run is made of, for both clocks: its settings and attachments, the path, the sinks.
struct RunParts {
    const PipelineSettings& settings;
    const PipelineAttachments& attachments;
    const haptics::ExplorationPath& path;
    ReliefSinks& sinks;
    Recorder* recorder;
};

// The haptic, video and sink statistics into m (the haptic side first among the sinks).
void fill_metrics(PipelineMetrics& m, const HapticSide& haptic, const VideoSide& video, const ReliefSinks& sinks);
// The result of a run: the metrics (filled), the last frame and its maps, the newest relief, the rows kept.
PipelineResult collect_result(PipelineMetrics m, const HapticSide& haptic, const VideoSide& video,
                              const StereoFrame& last_frame, realtime::LatestValue<ReliefSlot>& reliefs);

// The two clocks. Both fill `m` and write the recording; neither throws for an error during the
// run (it ends the run, in m.end_reason and m.error). The sinks are finished when they return.
PipelineResult run_simulated(StereoSource& source, const RunParts& parts, PipelineMetrics m);
PipelineResult run_real_time(StereoSource& source, const RunParts& parts, PipelineMetrics m);

}  // namespace videt::pipeline
