// videt.run: a live session — run_pipeline (pipeline/pipeline.hpp) on a thread of its own, each
// frame handed to a Python callback on a second thread that holds the GIL only while it calls.
//
// The pipeline tells a LiveView about each frame from its video thread, which must never wait
// for Python: the frame (left view, disparity, relief) is copied into the one pending slot
// (storage reused, nothing allocated once sizes settle) and the callback thread takes it from
// there. On the real clock, a frame that comes while the callback still has the previous one
// replaces the pending one (counted as skipped). On the simulated clock nothing is real time, so
// the video thread waits for the slot: every frame reaches the callback, deterministically.
//
// Written against today's PipelineOptions (settings and attachments in one struct) and LiveView.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "relief.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/error.hpp"
#include "videt/pipeline/pipeline.hpp"
#include "videt/pipeline/rectified_source.hpp"

namespace videt::python {
namespace {

// One frame as the callback gets it.
struct FrameCopy {
    std::int64_t index = 0;
    double capture_s = 0.0;
    bool has_left = false;
    ImageU8 left;
    ImageF32 disparity;
    relief::ReliefModel relief;
};

// The LiveView that hands frames over to the callback thread through one pending slot.
class FrameHandoff final : public pipeline::LiveView {
public:
    explicit FrameHandoff(bool every_frame) : every_frame_(every_frame) {}

    void begin(const pipeline::LiveRunInfo&) override {}
    void haptic(const haptics::TraceRow&) override {}
    void metrics(const pipeline::PipelineMetrics&) override {}
    void end(const pipeline::PipelineMetrics&) override {}

    void frame(const pipeline::LiveFrame& f) override {
        std::unique_lock lock(mutex_);
        if (every_frame_) changed_.wait(lock, [&] { return !full_ || closed_; });
        if (closed_) return;
        if (full_) ++skipped_;
        pending_.index = f.index;
        pending_.capture_s = f.capture_s;
        pending_.has_left = f.left != nullptr;
        if (f.left) pending_.left = *f.left;
        if (f.disparity) pending_.disparity = *f.disparity;
        if (f.relief) pending_.relief = *f.relief;
        full_ = true;
        changed_.notify_all();
    }

    // The callback thread: waits for a frame and swaps it into `out`; false once the run has
    // ended and no frame is left.
    bool take(FrameCopy& out) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return full_ || finished_; });
        if (!full_) return false;
        std::swap(pending_, out);
        full_ = false;
        changed_.notify_all();
        return true;
    }
    void finish() {  // the run has ended: no more frames
        const std::lock_guard lock(mutex_);
        finished_ = true;
        changed_.notify_all();
    }
    void close() {  // frames are no longer wanted (the callback failed): never wait for the slot
        const std::lock_guard lock(mutex_);
        closed_ = true;
        changed_.notify_all();
    }
    std::int64_t skipped() {
        const std::lock_guard lock(mutex_);
        return skipped_;
    }

private:
    const bool every_frame_;
    std::mutex mutex_;
    std::condition_variable changed_;
    FrameCopy pending_;
    bool full_ = false, finished_ = false, closed_ = false;
    std::int64_t skipped_ = 0;
};

struct RunSettings {
    std::string source, device, path, record, calibration;
    double seconds = 10.0, fps = 30.0, spin_us = 850.0;
    bool simulated = false, loop = false, pin_threads = true, realtime_priority = true;
    std::uint64_t seed = 1;
    std::pair<int, int> synthetic_size{640, 480};
    int max_disparity = 63, stereo_threads = 1, record_every = 1;
};

py::dict frame_dict(const FrameCopy& f) {
    py::dict d;
    d["index"] = f.index;
    d["capture_s"] = f.capture_s;
    d["left"] = f.has_left ? py::object(to_array(ImageU8(f.left))) : py::object(py::none());
    d["disparity"] = to_array(ImageF32(f.disparity));
    d["relief"] = PyRelief{std::make_shared<const relief::ReliefModel>(f.relief)};
    return d;
}

class LiveSession {
public:
    LiveSession(const RunSettings& s, std::function<void(py::dict)> on_frame)
        : on_frame_(std::move(on_frame)), handoff_(s.simulated) {
        if (!(s.spin_us >= 0.0 && s.spin_us <= 1000.0)) throw ParameterError("--spin-us", "must be in [0, 1000]");
        pipeline::SourceOptions so;
        so.frame_rate_hz = s.fps;
        so.loop = s.loop;
        so.seed = static_cast<std::uint32_t>(s.seed);
        so.max_disparity = s.max_disparity;
        std::tie(so.width, so.height) = s.synthetic_size;
        source_ = pipeline::open_source(s.source, so);
        if (!s.calibration.empty())
            source_ = pipeline::rectified_source(std::move(source_), calibration::read_calibration(s.calibration), s.calibration);
        options_.clock = s.simulated ? pipeline::ClockMode::simulated : pipeline::ClockMode::real_time;
        options_.seconds = s.seconds;
        options_.stereo.max_disparity = s.max_disparity;
        options_.stereo_threads = s.stereo_threads;
        options_.device = haptics::resolve_device_config(s.device, "--device");
        options_.path = s.path;
        options_.seed = s.seed;
        options_.record_dir = s.record;
        options_.record_every = s.record_every;
        options_.pin_threads = s.pin_threads;
        options_.realtime_priority = s.realtime_priority;
        options_.haptic_spin_s = s.spin_us * 1e-6;
        options_.stop = &stop_;
        if (on_frame_) options_.view = &handoff_;
        pipeline_ = std::thread([this] {
            try {
                result_ = pipeline::run_pipeline(*source_, options_);
            } catch (...) {
                error_ = std::current_exception();
            }
            handoff_.finish();
        });
        if (on_frame_) callbacks_ = std::thread([this] { call_back(); });
        waiter_ = std::thread([this] { wait_for_end(); });
    }

    ~LiveSession() {
        stop_ = true;
        py::gil_scoped_release release;  // the callback thread may be waiting for the GIL
        handoff_.close();
        waiter_.join();
    }

    void stop() { stop_ = true; }

    // Waits for the run's end (at most timeout_s when given); true when it has ended.
    bool join(std::optional<double> timeout_s) {
        py::gil_scoped_release release;
        std::unique_lock lock(done_mutex_);
        if (timeout_s) return done_changed_.wait_for(lock, std::chrono::duration<double>(*timeout_s), [&] { return done_; });
        done_changed_.wait(lock, [&] { return done_; });
        return true;
    }

    // The run's result, once it has ended (waiting for it): the pipeline's error or the callback's
    // exception is raised here.
    py::dict result() {
        join(std::nullopt);
        if (callback_error_) std::rethrow_exception(callback_error_);
        if (error_) std::rethrow_exception(error_);
        py::dict d;
        d["metrics"] = parse_json(result_.metrics.to_json());
        d["last_left"] = to_array(ImageU8(result_.last_left));
        d["last_disparity"] = to_array(ImageF32(result_.last_disparity));
        d["last_ground_truth"] = result_.last_ground_truth.empty() ? py::object(py::none())
                                                                    : py::object(to_array(ImageF32(result_.last_ground_truth)));
        d["last_relief"] = result_.last_relief ? py::object(py::cast(PyRelief{result_.last_relief})) : py::object(py::none());
        d["frames_delivered"] = delivered_.load();
        d["frames_skipped"] = handoff_.skipped();
        return d;
    }

    bool running() {
        const std::lock_guard lock(done_mutex_);
        return !done_;
    }
    std::int64_t delivered() const { return delivered_.load(); }

private:
    void call_back() {
        FrameCopy frame;
        while (handoff_.take(frame)) {
            py::gil_scoped_acquire gil;
            try {
                on_frame_(frame_dict(frame));
                ++delivered_;
            } catch (...) {
                callback_error_ = std::current_exception();
                stop_ = true;
                handoff_.close();
                return;
            }
        }
    }
    // The waiter thread: both others joined, the end announced.
    void wait_for_end() {
        pipeline_.join();
        if (callbacks_.joinable()) callbacks_.join();
        const std::lock_guard lock(done_mutex_);
        done_ = true;
        done_changed_.notify_all();
    }

    std::function<void(py::dict)> on_frame_;
    FrameHandoff handoff_;
    std::unique_ptr<pipeline::StereoSource> source_;
    pipeline::PipelineOptions options_;
    pipeline::PipelineResult result_;
    std::atomic<bool> stop_{false};
    std::atomic<std::int64_t> delivered_{0};
    std::exception_ptr error_, callback_error_;
    std::thread pipeline_, callbacks_, waiter_;
    std::mutex done_mutex_;
    std::condition_variable done_changed_;
    bool done_ = false;
};

}  // namespace

void bind_pipeline(py::module_& m) {
    py::class_<LiveSession>(m, "LiveSession", R"(A live session that videt.run() started: the pipeline on its own
thread, the per-frame callback on another. stop() ends it early; join(timeout) waits for its end;
result() waits and returns {metrics, last_left, last_disparity, last_ground_truth, last_relief,
frames_delivered, frames_skipped}, raising the pipeline's error or the callback's exception.)")
        .def("stop", &LiveSession::stop, "Ends the run at its next tick (as SIGINT ends `videt run`)")
        .def("join", &LiveSession::join, py::arg("timeout") = py::none(),
             "Waits for the run to end, at most timeout seconds when given; True when it has ended")
        .def("result", &LiveSession::result, "Waits for the end and returns the run's result (a dict)")
        .def_property_readonly("running", &LiveSession::running, "Whether the run is still going")
        .def_property_readonly("frames_delivered", &LiveSession::delivered, "Frames the callback has returned from");

    m.def(
        "run",
        [](const std::string& source, double seconds, bool simulated, double fps, bool loop, std::uint64_t seed,
           std::pair<int, int> synthetic_size, int max_disparity, int stereo_threads, const std::string& device,
           const std::string& path, const std::string& record, int record_every, const std::string& calibration,
           bool pin_threads, bool realtime_priority, double spin_us, std::function<void(py::dict)> on_frame) {
            const RunSettings s{.source = source, .device = device, .path = path, .record = record,
                                .calibration = calibration, .seconds = seconds, .fps = fps, .spin_us = spin_us,
                                .simulated = simulated, .loop = loop, .pin_threads = pin_threads,
                                .realtime_priority = realtime_priority, .seed = seed, .synthetic_size = synthetic_size,
                                .max_disparity = max_disparity, .stereo_threads = stereo_threads,
                                .record_every = record_every};
            return std::make_unique<LiveSession>(s, std::move(on_frame));
        },
        py::arg("source") = "synthetic:person", py::kw_only(), py::arg("seconds") = 10.0, py::arg("simulated") = false,
        py::arg("fps") = 30.0, py::arg("loop") = false, py::arg("seed") = 1, py::arg("synthetic_size") = std::pair{640, 480},
        py::arg("max_disparity") = 63, py::arg("stereo_threads") = 1, py::arg("device") = "three-wire",
        py::arg("path") = "row:0.42", py::arg("record") = "", py::arg("record_every") = 1, py::arg("calibration") = "",
        py::arg("pin_threads") = true, py::arg("realtime_priority") = true, py::arg("spin_us") = 850.0,
        py::arg("on_frame") = py::none(),
        R"(run(source="synthetic:person", *, seconds=10, simulated=False, on_frame=None, ...) -> LiveSession

Starts a live session as `videt run` does — capture, VSA, the relief, the 1 kHz haptic loop with the
simulated device and virtual user — on a thread of its own, and returns at once.
on_frame(frame) is called for each frame, on a thread of the session's, with a dict {index,
capture_s, left (uint8), disparity (float32, px), relief (videt.ReliefModel)}; it holds the GIL
only while it runs. On the real clock a frame that comes while it is still busy with the
previous one replaces that one (result()["frames_skipped"]); with simulated=True (the simulated
clock: deterministic, as fast as the CPU allows) every frame reaches it. An exception in it ends
the run and is raised by result().

Keywords (the `videt run` flags, dashes as underscores): source (synthetic:person, pairs:L,R,
sbs:FILE, interlaced:FILE, camera:N[,M]), seconds, simulated, fps, loop, seed, synthetic_size
(width, height), max_disparity, stereo_threads, device, path (row:F, raster, line:..., a file),
record (a folder), record_every, calibration (CALIB.json: the source is raw and rectified),
pin_threads (False: --no-pin), realtime_priority (False: --no-realtime-priority), spin_us.)");
}

}  // namespace videt::python
