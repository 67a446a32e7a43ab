#pragma once
// ReliefSinks: the attached relief sinks of one run (private to src/pipeline; relief_sink.hpp
// says what each is promised). The video thread tells them each relief; on the real clock an
// own_thread sink gets a latest-wins slot, pre-sized so that no relief allocates, and a thread
// that calls it; an at_once sink, and every sink on the simulated clock, is called directly.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "videt/pipeline/relief_sink.hpp"
#include "videt/realtime/latest_value.hpp"

namespace videt::pipeline {

class ReliefSinks {
public:
    // `threaded`: the real clock (own_thread sinks get their slot and thread). No null sinks.
    ReliefSinks(std::vector<ReliefSink*> sinks, bool threaded);
    ~ReliefSinks();  // finish()
    ReliefSinks(const ReliefSinks&) = delete;
    ReliefSinks& operator=(const ReliefSinks&) = delete;

    // Each sink's begin (the calling thread, before the run).
    void begin(const RunInfo& run);
    // Sizes every slot for reliefs like `shape` (its images and model copied in), then starts the
    // sinks' threads: once, before the first tell().
    void prepare(const ReliefFrame& shape);
    // The video thread: each sink told, none waited for. A direct sink's exception goes on up as
    // videt::Error("relief sink NAME: what").
    void tell(const ReliefFrame& frame);
    // The threads: each gets the newest relief it has not had, then ends (joined). Idempotent.
    void finish();
    // Each sink's end (the calling thread, after finish()).
    void end(const PipelineMetrics& final_metrics);
    // The first exception a sink's thread caught ("relief sink NAME: what"); empty: none.
    std::string error() const;
    // One entry per sink, in order, appended to `out`.
    void fill(std::vector<SinkMetrics>& out) const;

private:
    // A relief as the video thread copied it for a sink's thread.
    struct ReliefCopy {
        std::int64_t index = 0;
        double capture_s = 0.0;
        bool has_left = false;
        ImageU8 left;
        ImageF32 disparity;
        relief::ReliefModel model;
        float max_disparity_px = 0.0f;
    };
    struct Channel {
        ReliefSink* sink = nullptr;
        bool own_thread = false;
        std::unique_ptr<realtime::LatestValue<ReliefCopy>> slots;  // own_thread only
        std::atomic<std::uint64_t> sequence{0};
        std::atomic<bool> stop{false};
        std::atomic<std::int64_t> reliefs{0}, dropped{0};
        std::thread thread;
    };
    void serve(Channel& c);
    void fail(const Channel& c, const std::string& what);

    std::vector<std::unique_ptr<Channel>> channels_;
    mutable std::mutex error_mutex_;
    std::string error_;
};

}  // namespace videt::pipeline
