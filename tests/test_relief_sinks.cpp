// Relief sinks on the real clock (relief_sink.hpp): a sink that blocks inside its handler holds
// up neither the video side nor the other sinks — it misses the reliefs made meanwhile, counted
// as its drops — and one that throws ends the run with its name; a recorder of models is one.
// PipelineSettings compare and print whole.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"

#include "videt/error.hpp"
#include "videt/pipeline/model_recorder.hpp"
#include "videt/pipeline/pipeline.hpp"
#include "videt/pipeline/relief_sink.hpp"
#include "videt/pipeline/source.hpp"
#include "videt/relief/import.hpp"

namespace videt::pipeline {
namespace {

SourceOptions small_scene() {
    SourceOptions so;
    so.width = 160, so.height = 120, so.max_disparity = 15, so.frame_rate_hz = 60.0;
    return so;
}

PipelineSettings real_time_settings(const SourceOptions& so) {
    PipelineSettings o;
    o.clock = ClockMode::real_time;
    o.seconds = 60.0;  // the test's sinks end the run (the stop flag) long before
    o.stereo.max_disparity = so.max_disparity;
    o.device = haptics::default_device_config("three-wire");
    o.pin_threads = false;
    o.realtime_priority = false;
    return o;
}

// Counts the reliefs it is told, in its own thread, and notes whether they came in order.
struct CountingSink : ReliefSink {
    std::atomic<std::int64_t> count{0};
    std::int64_t last_index = -1;
    bool in_order = true;
    std::string name() const override { return "counting"; }
    void relief(const ReliefFrame& f) override {
        in_order = in_order && f.index > last_index;
        last_index = f.index;
        count.fetch_add(1);
    }
};

// Blocks inside its first call until the counting sink has had `enough` more reliefs (or a
// minute: the video side held up), then ends the run.
struct BlockingSink : ReliefSink {
    const CountingSink& other;
    std::atomic<bool>& stop;
    std::int64_t enough;
    std::int64_t calls = 0;
    bool released_by_progress = false;
    BlockingSink(const CountingSink& c, std::atomic<bool>& s, std::int64_t n) : other(c), stop(s), enough(n) {}
    std::string name() const override { return "blocking"; }
    void relief(const ReliefFrame&) override {
        if (calls++ > 0) return;
        const std::int64_t start = other.count.load();
        for (int i = 0; i < 60000 && !released_by_progress; ++i) {
            released_by_progress = other.count.load() >= start + enough;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        stop = true;
    }
};

TEST(ReliefSinks, ABlockedSinkHoldsUpNothingAndCountsWhatItMissed) {
    const SourceOptions so = small_scene();
    const auto source = open_source("synthetic:person", so);
    const PipelineSettings o = real_time_settings(so);
    std::atomic<bool> stop{false};
    CountingSink counting;
    BlockingSink blocking(counting, stop, 12);
    PipelineAttachments attached;
    attached.sinks = {&blocking, &counting};  // the blocked one first: told before the other every time
    attached.stop = &stop;
    const PipelineResult r = run_pipeline(*source, o, attached);
    ASSERT_EQ(r.metrics.end_reason, "interrupted") << r.metrics.error;
    EXPECT_TRUE(blocking.released_by_progress) << "the other sink got no reliefs while this one was blocked";
    EXPECT_TRUE(counting.in_order);
    const std::int64_t frames = r.metrics.stereo.frames;
    EXPECT_GE(frames, 12);
    const auto& told = r.metrics.relief.sinks;
    ASSERT_EQ(told.size(), 3u);
    EXPECT_EQ(told[0].name, "haptic");
    EXPECT_EQ(told[1].name, "blocking");
    EXPECT_EQ(told[2].name, "counting");
    // Every relief is either taken or dropped; the blocked sink took its first, then at most the
    // newest one when it was let go and one at the end, and dropped the rest.
    EXPECT_EQ(told[1].reliefs, blocking.calls);
    EXPECT_EQ(told[1].reliefs + told[1].dropped, frames);
    EXPECT_GE(told[1].dropped, 10);
    EXPECT_EQ(told[2].reliefs, counting.count.load());
    EXPECT_EQ(told[2].reliefs + told[2].dropped, frames);
    EXPECT_GE(told[2].reliefs, 12);
    // And in the JSON.
    const nlohmann::json j = nlohmann::json::parse(r.metrics.to_json());
    ASSERT_EQ(j["relief_sinks"].size(), 3u);
    EXPECT_EQ(j["relief_sinks"][1]["name"], "blocking");
    EXPECT_EQ(j["relief_sinks"][1]["dropped"], told[1].dropped);
}

struct ThrowingSink : ReliefSink {
    std::string name() const override { return "broken"; }
    void relief(const ReliefFrame&) override { throw std::runtime_error("disk full"); }
};

TEST(ReliefSinks, ASinkThatThrowsEndsTheRunWithItsName) {
    const SourceOptions so = small_scene();
    ThrowingSink broken;
    PipelineAttachments attached;
    attached.sinks = {&broken};
    for (const ClockMode clock : {ClockMode::real_time, ClockMode::simulated}) {
        const auto source = open_source("synthetic:person", so);
        PipelineSettings o = real_time_settings(so);
        o.clock = clock;
        o.seconds = 20.0;
        const PipelineResult r = run_pipeline(*source, o, attached);
        EXPECT_EQ(r.metrics.end_reason, "error");
        EXPECT_EQ(r.metrics.error, "relief sink broken: disk full");
    }
    attached.sinks = {nullptr};
    const auto source = open_source("synthetic:person", so);
    EXPECT_THROW(run_pipeline(*source, real_time_settings(so), attached), ParameterError);
}

// A run of the small scene with `models` attached, on `clock`, for `seconds`.
PipelineResult run_recording_models(ModelRecorder& models, ClockMode clock, double seconds) {
    const SourceOptions so = small_scene();
    const auto source = open_source("synthetic:person", so);
    PipelineSettings o = real_time_settings(so);
    o.clock = clock;
    o.seconds = seconds;
    PipelineAttachments attached;
    attached.sinks = {&models};
    return run_pipeline(*source, o, attached);
}

// A recorder of models as a sink: on the simulated clock every relief of the run is a model
// file that reads back onto the grid the run made; on the real clock the models written and
// the reliefs it missed add up to the frames.
TEST(ModelRecorder, WritesEveryReliefItTakesAsAModel) {
    const ScratchDir scratch;
    ModelRecorder simulated(scratch.file("simulated"));
    const PipelineResult r = run_recording_models(simulated, ClockMode::simulated, 0.25);
    ASSERT_EQ(r.metrics.end_reason, "time") << r.metrics.error;
    const std::int64_t frames = r.metrics.stereo.frames;
    EXPECT_EQ(frames, 15);  // 0.25 s at 60 fps
    EXPECT_EQ(simulated.models_written(), frames);
    for (std::int64_t k = 0; k < frames; ++k) EXPECT_TRUE(std::filesystem::exists(simulated.path_of(k))) << k;
    const relief::ReliefModel last = relief::read_ply_relief(simulated.path_of(frames - 1));
    EXPECT_EQ(last.columns(), r.last_relief->columns());
    EXPECT_EQ(last.rows(), r.last_relief->rows());
    EXPECT_NEAR(last.bounds().max_mm.z(), r.last_relief->bounds().max_mm.z(), 1e-3);

    ModelRecorder real_time(scratch.file("real_time"));
    const PipelineResult rt = run_recording_models(real_time, ClockMode::real_time, 1.0);
    ASSERT_EQ(rt.metrics.end_reason, "time") << rt.metrics.error;
    const SinkMetrics& told = rt.metrics.relief.sinks.at(1);
    EXPECT_EQ(told.name, "model_recorder");
    EXPECT_EQ(told.reliefs, real_time.models_written() + real_time.empty_skipped());
    EXPECT_EQ(told.reliefs + told.dropped, rt.metrics.stereo.frames);
    EXPECT_GE(real_time.models_written(), 1);
    EXPECT_THROW(ModelRecorder(simulated.path_of(0) + "/inside"), ParameterError);  // a file in the way
}

TEST(PipelineSettings, CompareAndPrintEveryFieldNestedOnesIncluded) {
    PipelineSettings a, b;
    EXPECT_TRUE(a == b);
    b.render.safety.max_force_n = 7.5;
    EXPECT_FALSE(a == b);
    b = a;
    b.device.pid.kp = 0.25;
    EXPECT_FALSE(a == b);
    b = a;
    b.relief.mapping.kind = relief::HeightMapKind::depth;
    EXPECT_FALSE(a == b);
    b = a;
    b.stereo.simd = SimdLevel::scalar;
    EXPECT_FALSE(a == b);
    b = a;
    b.user.steer_speed_mm_s = 61.0;
    EXPECT_FALSE(a == b);
    const nlohmann::json j = nlohmann::json::parse(a.to_json());
    EXPECT_EQ(j["clock"], "real_time");
    EXPECT_EQ(j["path"], "row:0.42");
    EXPECT_EQ(j["stereo"]["max_disparity"], 63);
    EXPECT_EQ(j["stereo"]["simd"], "best");
    EXPECT_EQ(j["relief"]["mapping"]["kind"], "linear");
    EXPECT_EQ(j["render"]["safety"]["max_force_n"], 8.0);
    EXPECT_EQ(j["device"]["name"], "three-wire");
    EXPECT_EQ(j["user"]["speed_mm_s"], 30.0);
    EXPECT_EQ(j.size(), 17u) << "every PipelineSettings field";
}

}  // namespace
}  // namespace videt::pipeline
