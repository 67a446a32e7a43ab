// The pipeline on the real clock: capture, video and haptic threads (and the relief sinks'); the
// calling thread drains the trace, rewrites the metrics and draws the status line.
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>

#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "core/realtime_thread.hpp"
#include "pipeline/recorder.hpp"
#include "pipeline/sides.hpp"
#include "videt/realtime/ring.hpp"
#include "videt/realtime/haptic_loop.hpp"

namespace videt::pipeline {
namespace {

// What the capture, video and calling threads share.
struct Shared {
    realtime::LatestValue<FrameSlot> frames;
    std::atomic<std::uint64_t> frame_sequence{0};
    std::atomic<bool> stop_video{false}, stop_haptic{false}, capture_done{false}, video_done{false};
    std::atomic<std::int64_t> captured{0}, dropped{0}, ring_dropped{0};
    SourceCost source_cost;  // the capture thread's; read once it has ended
    std::mutex error_mutex;
    std::string error;

    void wake() {
        frame_sequence.fetch_add(1);
        frame_sequence.notify_all();
    }
    void fail(const std::string& message) {
        std::lock_guard lock(error_mutex);
        if (error.empty()) error = message;
        stop_video = true;
    }
    std::string error_text() {
        std::lock_guard lock(error_mutex);
        return error;
    }
};

// Frame k is due k / rate after frame 0 arrived (its first rendering or decoding may take
// longer than the others: it does not make the next ones come early); a live source paces itself.
void capture_loop(StereoSource& source, Shared& s) {
    try {
        const double rate = source.frame_rate_hz();
        realtime::MonotonicClock clock;
        double start = 0.0;
        for (std::int64_t k = 0; !s.stop_video.load(); ++k) {
            if (!source.live() && k > 0) {
                const double due = start + static_cast<double>(k) / rate;
                if (clock.now_s() < due) clock.sleep_until_s(due);
            }
            FrameSlot& slot = s.frames.write_slot();
            const double asked_s = clock.now_s();
            if (!source.next(slot.frame)) break;
            slot.capture_s = clock.now_s();
            s.source_cost.ms.add((slot.capture_s - asked_s) * 1e3);
            if (k == 0) start = slot.capture_s;
            if (s.frames.publish()) s.dropped.fetch_add(1);
            s.captured.fetch_add(1);
            s.wake();
        }
    } catch (const std::exception& e) {
        s.fail(e.what());
    }
    s.capture_done = true;
    s.wake();
}

// VSA and the relief on the newest frame, waiting for the next one when there is none.
void video_loop(VideoSide& video, Shared& s) {
    try {
        while (!s.stop_video.load()) {
            const std::uint64_t seen = s.frame_sequence.load();
            if (!s.frames.refresh()) {
                if (s.capture_done.load() && !s.frames.fresh()) break;
                s.frame_sequence.wait(seen);
                continue;
            }
            video.process(s.frames.read_slot());
        }
    } catch (const std::exception& e) {
        s.fail(e.what());
    }
    s.video_done = true;
}

// The haptic thread gets the last CPU to itself: every other thread of the run keeps to the
// others — the calling thread (it writes the recordings) and, as they inherit it, the capture
// and video threads and the VSA pool's workers. Restores the caller's CPUs when it goes.
class CpuPlacement {
public:
    explicit CpuPlacement(bool pin) {
        const int cpus = static_cast<int>(std::thread::hardware_concurrency());
        restore_ = pthread_getaffinity_np(pthread_self(), sizeof caller_, &caller_) == 0;
        if (!pin || cpus < 2) return;
        pinned_ = pin_to_cpus(0, cpus - 2);
        haptic_cpu_ = cpus - 1;
    }
    ~CpuPlacement() {
        if (pinned_ && restore_) pthread_setaffinity_np(pthread_self(), sizeof caller_, &caller_);
    }
    int haptic_cpu() const { return haptic_cpu_; }

private:
    cpu_set_t caller_{};
    bool restore_ = false, pinned_ = false;
    int haptic_cpu_ = -1;
};

void fill_loop_metrics(HapticLoopMetrics& m, const realtime::HapticLoopResult& r) {
    m.haptic_rate_hz = r.rate_hz;
    m.haptic_period_p99_dev_ms = r.period_p99_dev_ms;
    m.haptic_period_max_dev_ms = r.period_max_dev_ms;
    m.haptic_overruns_over_1ms = r.overruns_over_threshold;
    m.haptic_overruns_host = r.overruns_host;
    m.haptic_overruns_own = r.overruns_own;
    m.haptic_missed_ticks = r.missed_ticks;
    m.haptic_tick_ms_p99 = r.tick_ms_p99;
    m.haptic_tick_ms_max = r.tick_ms_max;
    m.haptic_realtime_priority = r.realtime_priority;
    m.haptic_cpu = r.cpu;
}

// The calling thread while the others run: drains the trace, shows the status line, rewrites
// metrics.json once a second, and ends the run (returns the end reason).
class Monitor {
public:
    Monitor(const RunParts& parts, const PipelineMetrics& m, Shared& s, const VideoSide& video, const HapticSide& haptic,
            const realtime::HapticLoop& loop, realtime::SpscRing<haptics::TraceRow>& ring, double origin)
        : o_(parts.settings), a_(parts.attachments), sinks_(parts.sinks), m_(m), s_(s), video_(video), haptic_(haptic),
          loop_(loop), ring_(ring), recorder_(parts.recorder), origin_(origin) {}

    std::string run() {
        realtime::MonotonicClock clock;
        double next_status = origin_ + 0.25, next_metrics = origin_ + 1.0, next_view = origin_ + 0.25;
        for (;;) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            const double t = clock.now_s();
            drain();
            if (a_.stop && a_.stop->load()) return "interrupted";
            if (const std::string e = sinks_.error(); !e.empty()) s_.fail(e);
            if (!s_.error_text().empty()) return "error";
            // The device's own word first: a fault or its emergency stop may also silence it.
            if (a_.hardware && a_.hardware->faulted()) return "device_fault";
            if (a_.hardware && a_.hardware->emergency_stopped()) return "emergency_stop";
            if (a_.hardware && a_.hardware->lost()) return "device_lost";
            if (s_.video_done.load()) return "source_ended";
            if (t - origin_ >= o_.seconds) return "time";
            if (a_.status && t >= next_status) {
                std::fprintf(a_.status, "\r\033[K%s", live(t - origin_).status_line().c_str());
                std::fflush(a_.status);
                next_status += 0.25;
            }
            if (a_.view && t >= next_view) {
                a_.view->metrics(live(t - origin_));
                next_view += 0.25;
            }
            if (recorder_ && t >= next_metrics) {
                recorder_->metrics(live(t - origin_));
                next_metrics += 1.0;
            }
        }
    }

    void drain() {
        ring_.drain([&](const haptics::TraceRow& row) {
            if (recorder_) recorder_->trace_row(row);
            if (a_.view && trace_rows_ % kLiveViewTickStride == 0) a_.view->haptic(row);
            ++trace_rows_;
        });
        if (recorder_) recorder_->flush();
    }
    std::int64_t trace_rows() const { return trace_rows_; }

private:
    // The counters kept live during the run.
    PipelineMetrics live(double elapsed) const {
        PipelineMetrics s = m_;
        s.seconds = elapsed;
        s.stereo.frames = video_.frames();
        s.source.frames_captured = s_.captured.load();
        s.source.dropped_frames = s_.dropped.load();
        s.stereo.stereo_fps = elapsed > 0 ? s.stereo.frames / elapsed : 0.0;
        s.haptic.haptic_ticks = haptic_.ticks();
        s.haptic.haptic_rate_hz = loop_.rate_hz();
        s.haptic.haptic_overruns_over_1ms = loop_.overruns();
        s.haptic.max_force_n = haptic_.last_force_n();
        s.haptic.latency_ms_last = haptic_.last_latency_ms();
        s.end_reason = "running";
        return s;
    }

    const PipelineSettings& o_;
    const PipelineAttachments& a_;
    const ReliefSinks& sinks_;
    const PipelineMetrics& m_;
    Shared& s_;
    const VideoSide& video_;
    const HapticSide& haptic_;
    const realtime::HapticLoop& loop_;
    realtime::SpscRing<haptics::TraceRow>& ring_;
    Recorder* recorder_;
    double origin_;
    std::int64_t trace_rows_ = 0;
};

}  // namespace

PipelineResult run_real_time(StereoSource& source, const RunParts& parts, PipelineMetrics m) {
    const PipelineSettings& o = parts.settings;
    const PipelineAttachments& a = parts.attachments;
    realtime::MonotonicClock clock;
    const double origin = clock.now_s(), period = o.device.control_period_s();
    const CpuPlacement placement(o.pin_threads);  // before the threads and the VSA pool are made
    Shared s;
    realtime::LatestValue<ReliefSlot> reliefs(&ReliefSlot::make);
    HapticSide haptic(o, a, reliefs, parts.path, static_cast<std::int64_t>(std::llround(o.seconds / period)));
    VideoSide video(o, source.width(), source.height(), reliefs, &parts.sinks, parts.recorder, origin);
    realtime::SpscRing<haptics::TraceRow> ring(1 << 14);
    realtime::HapticLoopOptions lo;
    lo.period_s = period;
    lo.spin_s = o.haptic_spin_s;
    lo.realtime_priority = o.realtime_priority;
    lo.cpu = placement.haptic_cpu();
    realtime::HapticLoop loop(lo, clock);

    std::thread capture([&] { capture_loop(source, s); });
    std::thread processing([&] { video_loop(video, s); });
    if (o.realtime_priority) m.haptic.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    realtime::HapticLoopResult loop_result;
    std::thread haptic_thread([&] {
        // The stop signals' handlers run on another thread (they write a real device's disable,
        // which must not interrupt this thread's command): serial_wire_device.hpp.
        sigset_t stop_signals;
        sigemptyset(&stop_signals);
        for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGABRT}) sigaddset(&stop_signals, sig);
        pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
        haptics::TraceRow row;
        try {
            loop_result = loop.run(
                [&](double start_s) {
                    haptic.tick(start_s, row);
                    if (!ring.push(row)) s.ring_dropped.fetch_add(1, std::memory_order_relaxed);
                },
                s.stop_haptic);
        } catch (const std::exception& e) {  // the simulated plant went non-finite: the run stops
            s.fail(e.what());
        }
    });

    Monitor monitor(parts, m, s, video, haptic, loop, ring, origin);
    m.end_reason = monitor.run();
    const double end = clock.now_s();
    s.stop_video = true;
    s.wake();
    processing.join();
    capture.join();
    parts.sinks.finish();
    s.stop_haptic = true;
    haptic_thread.join();
    monitor.drain();
    if (a.status) {
        std::fprintf(a.status, "\r\033[K");
        std::fflush(a.status);
    }
    if (m.haptic.memory_locked) munlockall();
    if (const std::string e = parts.sinks.error(); !e.empty()) s.fail(e);  // one that failed at the end
    m.error = s.error_text();
    m.seconds = end - origin;
    m.source.frames_captured = s.captured.load();
    m.source.dropped_frames = s.dropped.load();
    s.source_cost.fill(m.source);
    fill_loop_metrics(m.haptic, loop_result);
    m.haptic.trace_rows = monitor.trace_rows();
    m.haptic.trace_rows_dropped = s.ring_dropped.load();
    fill_metrics(m, haptic, video, parts.sinks);
    if (a.hardware) m.device_link = a.hardware->link_metrics();  // the device reports its link's part
    // The frame VSA took last is in the reader's slot of `frames`.
    return collect_result(std::move(m), haptic, video, s.frames.read_slot().frame, reliefs);
}

}  // namespace videt::pipeline
