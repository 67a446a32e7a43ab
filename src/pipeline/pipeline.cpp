// The pipeline: video side (capture, VSA, relief) and haptic side (1 kHz loop), real or simulated clock.
#include "videt/pipeline/pipeline.hpp"

#include <pthread.h>
#include <sys/mman.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "pipeline/recorder.hpp"
#include "videt/error.hpp"
#include "videt/haptics/exploration_path.hpp"
#include "videt/haptics/relief_surface.hpp"
#include "videt/haptics/simulated_wire_device.hpp"
#include "videt/pipeline/latest.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/thread_pool.hpp"

namespace videt::pipeline {
namespace {

using haptics::Vec3;

double now_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleep_until_s(double t) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(std::floor(t));
    ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
    if (ts.tv_nsec >= 1000000000L) {
        ts.tv_sec += 1;
        ts.tv_nsec -= 1000000000L;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

// A relief published to the haptic side: the model, its haptic surface (built once per slot and
// kept: rebuilding the model in place keeps the surface valid), and where it came from.
struct ReliefSlot {
    std::shared_ptr<relief::ReliefModel> model;
    std::unique_ptr<haptics::ReliefSurface> surface;
    double capture_s = 0.0;
    std::int64_t frame = -1;
    static ReliefSlot make() {
        ReliefSlot s;
        s.model = std::make_shared<relief::ReliefModel>();
        s.surface = std::make_unique<haptics::ReliefSurface>(s.model);
        return s;
    }
};

struct FrameSlot {
    StereoFrame frame;
    double capture_s = 0.0;  // clock time when the source delivered it
};

// Single-producer single-consumer ring of trace rows, haptic thread → writer; fixed capacity.
class TraceRing {
public:
    explicit TraceRing(std::size_t capacity) : rows_(capacity) {}
    bool push(const TraceRow& row) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= rows_.size()) return false;
        rows_[head % rows_.size()] = row;
        head_.store(head + 1, std::memory_order_release);
        return true;
    }
    template <typename Fn>
    void drain(Fn&& fn) {
        const std::size_t head = head_.load(std::memory_order_acquire);
        std::size_t tail = tail_.load(std::memory_order_relaxed);
        for (; tail != head; ++tail) fn(rows_[tail % rows_.size()]);
        tail_.store(tail, std::memory_order_release);
    }

private:
    std::vector<TraceRow> rows_;
    std::atomic<std::size_t> head_{0}, tail_{0};
};

relief::ReliefParams video_relief_params(const PipelineOptions& o) {
    relief::ReliefParams p = o.relief;
    if (!p.mapping.fixed_range) {
        p.mapping.fixed_range = true;
        p.mapping.disparity_min_px = o.stereo.min_disparity;
        p.mapping.disparity_max_px = o.stereo.max_disparity;
    }
    return p;
}

haptics::ExplorationPath make_path(const PipelineOptions& o, const relief::ReliefModel& shape) {
    const double ex = shape.extent_x_mm(), ey = shape.extent_y_mm(), m = o.margin_mm;
    if (o.path.rfind("row:", 0) == 0) {
        double f = 0.0;
        try {
            std::size_t used = 0;
            f = std::stod(o.path.substr(4), &used);
            if (used != o.path.size() - 4) throw std::invalid_argument("trailing");
        } catch (const std::exception&) {
            throw Error("--path " + o.path + ": expected row:F with F in [0, 1]");
        }
        if (!(f >= 0.0 && f <= 1.0)) throw Error("--path " + o.path + ": expected row:F with F in [0, 1]");
        const double y = ey * (1.0 - f);
        return haptics::ExplorationPath::line({m, y}, {ex - m, y});
    }
    return haptics::ExplorationPath::parse(o.path, m, m, ex - m, ey - m, 20.0, "--path");
}

// The virtual user's path and the relief must lie where the device can measure the thimble.
void check_workspace(const PipelineOptions& o, const relief::ReliefModel& shape) {
    if (o.hardware) return;
    const haptics::ExplorationPath path = make_path(o, shape);
    const Vec3& lo = o.device.workspace_min_mm;
    const Vec3& hi = o.device.workspace_max_mm;
    for (const haptics::Vec2& p : path.points())
        if (p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y())
            throw Error("--path: point (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                        ") mm lies outside the workspace of device " + o.device.name);
    if (o.relief.height_mm + 10.0 > hi.z())
        throw Error("--device " + o.device.name + ": the relief (" + std::to_string(o.relief.height_mm) +
                    " mm high) and the finger's start above it do not fit under the workspace top (" +
                    std::to_string(hi.z()) + " mm)");
}

double bad_share(const ImageF32& disparity, const ImageF32& gt) {
    if (gt.empty() || !gt.same_size(disparity)) return std::numeric_limits<double>::quiet_NaN();
    std::int64_t n = 0, bad = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
        const float g = gt.data()[i], d = disparity.data()[i];
        if (!std::isfinite(g)) continue;
        ++n;
        if (!std::isfinite(d) || std::fabs(d - g) > 1.0f) ++bad;
    }
    return n ? static_cast<double>(bad) / n : 0.0;
}

// The haptic side, the same for both clocks: adopt the newest relief, one controller tick on
// the device, advance the simulated plant, gather statistics. Nothing in tick() allocates.
class HapticSide {
public:
    HapticSide(const PipelineOptions& o, LatestValue<ReliefSlot>& reliefs, const relief::ReliefModel& shape,
               std::size_t sample_capacity)
        : config_(o.device),
          path_(make_path(o, shape)),
          user_(o.user, path_),
          controller_(o.device, o.render),
          reliefs_(reliefs),
          latency_ms_(0.01, 200000),
          period_dev_ms_(0.001, 100000),
          plot_every_(std::max(1, o.plot_every_ticks)) {
        haptics::validate(config_, "--device");
        const double start_z = o.relief.height_mm + 10.0;
        if (o.hardware) {
            device_ = o.hardware;
        } else {
            user_.reset(start_z);
            sim_ = std::make_unique<haptics::SimulatedWireDevice>(config_, o.seed);
            sim_->reset(user_.position_mm(), config_.tension_min_n);
            user_.reset(start_z, sim_->cable_force_n());
            device_ = sim_.get();
        }
        substeps_ = config_.physics_substeps();
        dt_ = config_.control_period_s() / substeps_;
        controller_.reset(o.hardware ? Vec3(config_.home_mm) : user_.position_mm());
        samples_.reserve(sample_capacity);
    }

    // One tick at clock time clock_s (for the latency of a newly adopted relief).
    void tick(double clock_s, TraceRow& row) {
        if (reliefs_.refresh()) {
            const ReliefSlot& s = reliefs_.read_slot();
            controller_.set_surface(s.surface.get());
            const double latency_ms = (clock_s - s.capture_s) * 1e3;
            latency_ms_.add(latency_ms);
            last_latency_ms_.store(latency_ms, std::memory_order_relaxed);
        }
        controller_.tick(*device_, tick_);
        const haptics::Surface* surface = controller_.surface();
        const Vec3& x = tick_.thimble_mm;
        const double surface_z = surface && !surface->empty() ? surface->height_mm(x.x(), x.y())
                                                              : std::numeric_limits<double>::quiet_NaN();
        const int n = config_.wire_count;
        row.t_s = tick_.time_s;
        row.surface_z_mm = surface_z;
        row.contact = tick_.contact;
        for (int a = 0; a < 3; ++a) {
            row.thimble_mm[a] = x[a];
            row.proxy_mm[a] = tick_.proxy_mm[a];
            row.ideal_force_n[a] = tick_.ideal_force_n[a];
            row.force_n[a] = tick_.applied_force_n[a];
        }
        for (int w = 0; w < n; ++w) {
            row.tension_n[w] = tick_.measured_tension_n[w];
            row.torque_nm[w] = tick_.torque_nm[w];
            tension_min_ = std::min(tension_min_, tick_.measured_tension_n[w]);
            tension_max_ = std::max(tension_max_, tick_.measured_tension_n[w]);
            setpoint_min_ = std::min(setpoint_min_, tick_.setpoint_n[w]);
            setpoint_max_ = std::max(setpoint_max_, tick_.setpoint_n[w]);
        }
        const double force = tick_.applied_force_n.norm();
        max_force_ = std::max(max_force_, force);
        if (ticks_ > 0)
            max_force_rate_ = std::max(max_force_rate_, (tick_.applied_force_n - last_force_).norm() / config_.control_period_s());
        last_force_ = tick_.applied_force_n;
        if (tick_.contact) ++contact_ticks_;
        if (ticks_ % plot_every_ == 0 && samples_.size() < samples_.capacity())
            samples_.push_back(haptics::TraceSample{
                static_cast<float>(tick_.time_s), static_cast<float>(x.x()), static_cast<float>(x.y()),
                static_cast<float>(x.z()), static_cast<float>(tick_.proxy_mm.z()), static_cast<float>(surface_z),
                tick_.contact});
        ++ticks_;
        ticks_shared_.store(ticks_, std::memory_order_relaxed);
        last_force_n_.store(force, std::memory_order_relaxed);
        if (sim_)
            for (int s = 0; s < substeps_; ++s) {
                const Vec3 f = sim_->step(dt_, user_.position_mm(), user_.velocity_mm_s());
                user_.step(dt_, f);
            }
    }

    void fill(PipelineMetrics& m) const {
        m.haptic_ticks = ticks_;
        m.latency_samples = latency_ms_.count();
        m.latency_ms_p50 = latency_ms_.quantile(0.50);
        m.latency_ms_p95 = latency_ms_.quantile(0.95);
        m.latency_ms_max = latency_ms_.max();
        m.contact_share = ticks_ ? static_cast<double>(contact_ticks_) / ticks_ : 0.0;
        m.max_force_n = max_force_;
        m.max_force_rate_n_per_s = max_force_rate_;
        const bool any = ticks_ > 0;
        m.tension_min_n = any ? tension_min_ : 0.0;
        m.tension_max_n = any ? tension_max_ : 0.0;
        m.setpoint_min_n = any ? setpoint_min_ : 0.0;
        m.setpoint_max_n = any ? setpoint_max_ : 0.0;
        m.tension_limit_min_n = config_.tension_min_n;
        m.tension_limit_max_n = config_.tension_max_n;
    }

    const haptics::WireDeviceConfig& config() const { return config_; }
    FixedHistogram& period_deviation_ms() { return period_dev_ms_; }
    std::int64_t ticks() const { return ticks_shared_.load(std::memory_order_relaxed); }  // any thread
    double last_force_n() const { return last_force_n_.load(std::memory_order_relaxed); }
    double last_latency_ms() const { return last_latency_ms_.load(std::memory_order_relaxed); }
    std::vector<haptics::TraceSample>& samples() { return samples_; }

private:
    haptics::WireDeviceConfig config_;
    haptics::ExplorationPath path_;
    haptics::VirtualUser user_;
    haptics::HapticController controller_;
    std::unique_ptr<haptics::SimulatedWireDevice> sim_;
    haptics::WireDevice* device_ = nullptr;
    LatestValue<ReliefSlot>& reliefs_;
    haptics::HapticTick tick_;
    int substeps_ = 1;
    double dt_ = 0.0;
    FixedHistogram latency_ms_;
    FixedHistogram period_dev_ms_;
    int plot_every_;
    std::vector<haptics::TraceSample> samples_;
    std::int64_t ticks_ = 0, contact_ticks_ = 0;
    double max_force_ = 0.0, max_force_rate_ = 0.0;
    Vec3 last_force_ = Vec3::Zero();
    double tension_min_ = std::numeric_limits<double>::infinity(), tension_max_ = -std::numeric_limits<double>::infinity();
    double setpoint_min_ = std::numeric_limits<double>::infinity(), setpoint_max_ = -std::numeric_limits<double>::infinity();
    std::atomic<double> last_force_n_{0.0};
    std::atomic<std::int64_t> ticks_shared_{0};  // ticks_, for other threads
    std::atomic<double> last_latency_ms_{0.0};
};

// The video side after capture: VSA, relief rebuild into the free slot, publication, recording.
class VideoSide {
public:
    VideoSide(const PipelineOptions& o, int width, int height, LatestValue<ReliefSlot>& reliefs, Recorder* recorder,
              double clock_origin_s)
        : pool_(o.stereo_threads),
          matcher_(o.stereo, width, height, pool_),
          relief_params_(video_relief_params(o)),
          reliefs_(reliefs),
          recorder_(recorder),
          record_every_(o.record_every),
          origin_s_(clock_origin_s) {
        stereo_ms_.reserve(1 << 16);
    }

    void process(const FrameSlot& f) {
        const double t0 = now_s();
        matcher_.compute(f.frame.left, f.frame.right, result_);
        const double t1 = now_s();
        ReliefSlot& r = reliefs_.write_slot();
        r.model->rebuild(result_.disparity, relief_params_);
        r.capture_s = f.capture_s;
        r.frame = f.frame.index;
        const double t2 = now_s();
        if (reliefs_.publish()) ++reliefs_unused_;
        if (frames_ == 0) first_capture_s_ = f.capture_s;
        last_capture_s_ = f.capture_s;
        ++frames_;
        frames_shared_.store(frames_, std::memory_order_relaxed);
        const double stereo_ms = (t1 - t0) * 1e3, relief_ms = (t2 - t1) * 1e3;
        if (stereo_ms_.size() < stereo_ms_.capacity()) stereo_ms_.push_back(stereo_ms);
        relief_ms_sum_ += relief_ms;
        relief_ms_max_ = std::max(relief_ms_max_, relief_ms);
        const double bad = bad_share(result_.disparity, f.frame.ground_truth_px);
        if (std::isfinite(bad)) {
            bad_sum_ += bad;
            ++scored_;
        }
        if (recorder_) {
            if (record_every_ > 0 && f.frame.index % record_every_ == 0) recorder_->disparity(f.frame.index, result_.disparity);
            recorder_->frame_row(f.frame.index, f.frame.source_time_s, f.capture_s - origin_s_, stereo_ms, relief_ms, bad);
        }
    }

    void fill(PipelineMetrics& m) const {
        m.frames = frames_;
        m.reliefs_unused = reliefs_unused_;
        // Sustained rate: frames between the first and the last one taken, over the time between
        // their captures (start-up and the run's end do not count).
        const double span = last_capture_s_ - first_capture_s_;
        m.stereo_fps = frames_ > 1 && span > 0 ? (frames_ - 1) / span : 0.0;
        if (!stereo_ms_.empty()) {
            std::vector<double> v = stereo_ms_;
            std::sort(v.begin(), v.end());
            double sum = 0;
            for (double x : v) sum += x;
            m.stereo_ms_mean = sum / v.size();
            m.stereo_ms_p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * v.size()))];
            m.stereo_ms_max = v.back();
        }
        m.relief_ms_mean = frames_ ? relief_ms_sum_ / frames_ : 0.0;
        m.relief_ms_max = relief_ms_max_;
        m.frames_scored = scored_;
        m.bad_1px_share_mean = scored_ ? bad_sum_ / scored_ : 0.0;
    }

    const stereo::StereoResult& result() const { return result_; }
    std::int64_t frames() const { return frames_shared_.load(std::memory_order_relaxed); }  // any thread
    const relief::ReliefParams& relief_params() const { return relief_params_; }

private:
    ThreadPool pool_;
    stereo::StereoMatcher matcher_;
    stereo::StereoResult result_;
    relief::ReliefParams relief_params_;
    LatestValue<ReliefSlot>& reliefs_;
    Recorder* recorder_;
    int record_every_;
    double origin_s_;
    std::int64_t frames_ = 0, reliefs_unused_ = 0, scored_ = 0;
    std::vector<double> stereo_ms_;
    double relief_ms_sum_ = 0.0, relief_ms_max_ = 0.0, bad_sum_ = 0.0;
    double first_capture_s_ = 0.0, last_capture_s_ = 0.0;
    std::atomic<std::int64_t> frames_shared_{0};  // frames_, for other threads
};

void check_options(const PipelineOptions& o, const StereoSource& source) {
    if (!(o.seconds > 0.0) || !std::isfinite(o.seconds) || o.seconds > 24 * 3600.0)
        throw Error("--seconds: must be in (0, 86400]");
    if (o.stereo_threads < 1 || o.stereo_threads > 64) throw Error("--stereo-threads: must be in [1, 64]");
    if (o.record_every < 0) throw Error("--record-every: must be >= 0 (0: no disparity frames)");
    o.stereo.validate(source.width(), source.height());
    o.relief.validate();
    haptics::validate(o.device, "--device");
}

void set_affinity(pthread_t t, int first_cpu, int last_cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c = first_cpu; c <= last_cpu; ++c) CPU_SET(c, &set);
    pthread_setaffinity_np(t, sizeof set, &set);
}

void finish_metrics(PipelineMetrics& m, const HapticSide& haptic, const VideoSide& video) {
    haptic.fill(m);
    video.fill(m);
    m.latency_ms_last = haptic.last_latency_ms();
}

PipelineResult collect(PipelineMetrics m, HapticSide& haptic, const VideoSide& video, const StereoFrame& last_frame,
                       LatestValue<ReliefSlot>& reliefs) {
    PipelineResult r;
    r.metrics = std::move(m);
    r.samples = std::move(haptic.samples());
    r.last_disparity = video.result().disparity;
    r.last_left = last_frame.left;
    r.last_ground_truth = last_frame.ground_truth_px;
    // The newest relief: the published one if the haptic side has not taken it, else its own.
    reliefs.refresh();
    r.last_relief = reliefs.read_slot().model;
    return r;
}

}  // namespace

std::string trace_csv_header(int wires) { return haptics::trace_header(wires); }

int format_trace_row(const TraceRow& row, int wires, char* buffer, int capacity) {
    int used = 0;
    auto add = [&](double v, bool integer = false) {
        if (used > 0 && used < capacity - 1) buffer[used++] = ',';
        const int w = integer ? std::snprintf(buffer + used, capacity - used, "%d", static_cast<int>(v))
                              : std::snprintf(buffer + used, capacity - used, "%.6g", v);
        if (w > 0) used = std::min(used + w, capacity - 2);
    };
    add(row.t_s);
    for (double v : row.thimble_mm) add(v);
    for (double v : row.proxy_mm) add(v);
    add(row.surface_z_mm);
    add(row.contact ? 1 : 0, true);
    for (double v : row.ideal_force_n) add(v);
    for (double v : row.force_n) add(v);
    for (int w = 0; w < wires; ++w) add(row.tension_n[w]);
    for (int w = 0; w < wires; ++w) add(row.torque_nm[w]);
    buffer[used++] = '\n';
    buffer[used] = '\0';
    return used;
}

PipelineResult run_pipeline(StereoSource& source, const PipelineOptions& o) {
    check_options(o, source);
    PipelineMetrics m;
    m.source = source.description();
    m.clock = o.clock == ClockMode::real_time ? "real_time" : "simulated";
    m.width = source.width();
    m.height = source.height();
    m.max_disparity = o.stereo.max_disparity;
    m.stereo_threads = o.stereo_threads;

    LatestValue<ReliefSlot> reliefs(&ReliefSlot::make);
    // The model's extents (for the user's path) from a flat map of the source's size.
    const relief::ReliefModel shape =
        relief::ReliefModel::build(ImageF32(source.width(), source.height(), 1, static_cast<float>(o.stereo.max_disparity)),
                                   video_relief_params(o));
    check_workspace(o, shape);
    std::unique_ptr<Recorder> recorder;
    if (!o.record_dir.empty()) recorder = std::make_unique<Recorder>(o.record_dir, o.device.wire_count);

    const double period = o.device.control_period_s();
    const auto total_ticks = static_cast<std::int64_t>(std::llround(o.seconds / period));
    const std::size_t sample_capacity = static_cast<std::size_t>(total_ticks / std::max(1, o.plot_every_ticks) + 2);

    if (o.clock == ClockMode::simulated) {
        HapticSide haptic(o, reliefs, shape, sample_capacity);
        VideoSide video(o, source.width(), source.height(), reliefs, recorder.get(), 0.0);
        PipelineResult kept;
        if (o.keep_rows) kept.rows.reserve(static_cast<std::size_t>(total_ticks));
        FrameSlot frame;
        const double frame_period = 1.0 / source.frame_rate_hz();
        double next_frame_s = 0.0;
        bool ended = false;
        m.end_reason = "time";
        TraceRow row{};
        std::int64_t k = 0;
        try {
            for (; k < total_ticks; ++k) {
                const double t = static_cast<double>(k) * period;
                while (!ended && next_frame_s <= t + 1e-9) {
                    if (!source.next(frame.frame)) {
                        ended = true;
                        break;
                    }
                    frame.capture_s = next_frame_s;
                    ++m.frames_captured;
                    video.process(frame);
                    next_frame_s += frame_period;
                }
                if (ended) {
                    m.end_reason = "source_ended";
                    break;
                }
                if (o.stop && o.stop->load()) {
                    m.end_reason = "interrupted";
                    break;
                }
                haptic.tick(t, row);
                if (recorder) recorder->trace_row(row);
                if (o.keep_rows) kept.rows.push_back(row);
            }
        } catch (const Error& e) {
            m.end_reason = "error";
            m.error = e.what();
        }
        m.seconds = static_cast<double>(k) * period;
        m.haptic_rate_hz = o.device.control_rate_hz;
        m.trace_rows = haptic.ticks();
        finish_metrics(m, haptic, video);
        if (recorder) {
            recorder->flush();
            recorder->metrics(m);
        }
        PipelineResult r = collect(std::move(m), haptic, video, frame.frame, reliefs);
        r.rows = std::move(kept.rows);
        return r;
    }

    // ---- real time ---------------------------------------------------------------------
    const double origin = now_s();
    LatestValue<FrameSlot> frames;
    std::atomic<std::uint64_t> frame_sequence{0};
    std::atomic<bool> stop_video{false}, stop_haptic{false}, capture_done{false}, video_done{false};
    std::atomic<std::int64_t> captured{0}, dropped{0};
    std::mutex error_mutex;
    std::string error;
    auto fail = [&](const std::string& message) {
        std::lock_guard lock(error_mutex);
        if (error.empty()) error = message;
        stop_video = true;
    };

    // The haptic thread gets the last CPU to itself: every other thread of the run keeps to the
    // others — this one (it writes the recordings) and, as they inherit it, the capture and
    // video threads and the VSA pool's workers.
    const int cpus = static_cast<int>(std::thread::hardware_concurrency());
    cpu_set_t caller_cpus;
    const bool restore_caller = pthread_getaffinity_np(pthread_self(), sizeof caller_cpus, &caller_cpus) == 0;
    const bool pinned = o.pin_threads && cpus >= 2;
    if (pinned) set_affinity(pthread_self(), 0, cpus - 2);

    HapticSide haptic(o, reliefs, shape, sample_capacity);
    VideoSide video(o, source.width(), source.height(), reliefs, recorder.get(), origin);
    TraceRing ring(1 << 14);
    std::atomic<std::int64_t> ring_dropped{0};

    std::thread capture([&] {
        try {
            // Frame k is due k / rate after frame 0 arrived (its first rendering or decoding
            // may take longer than the others: it does not make the next ones come early).
            const double rate = source.frame_rate_hz();
            double start = 0.0;
            for (std::int64_t k = 0; !stop_video.load(); ++k) {
                if (!source.live() && k > 0) {
                    const double due = start + static_cast<double>(k) / rate;
                    if (now_s() < due) sleep_until_s(due);
                }
                FrameSlot& slot = frames.write_slot();
                if (!source.next(slot.frame)) break;
                slot.capture_s = now_s();
                if (k == 0) start = slot.capture_s;
                if (frames.publish()) dropped.fetch_add(1);
                captured.fetch_add(1);
                frame_sequence.fetch_add(1);
                frame_sequence.notify_all();
            }
        } catch (const std::exception& e) {
            fail(e.what());
        }
        capture_done = true;
        frame_sequence.fetch_add(1);
        frame_sequence.notify_all();
    });

    std::thread processing([&] {
        try {
            while (!stop_video.load()) {
                const std::uint64_t seen = frame_sequence.load();
                if (!frames.refresh()) {
                    if (capture_done.load() && !frames.fresh()) break;
                    frame_sequence.wait(seen);
                    continue;
                }
                video.process(frames.read_slot());
            }
        } catch (const std::exception& e) {
            fail(e.what());
        }
        video_done = true;
    });

    std::atomic<double> haptic_first_s{0.0}, haptic_last_s{0.0};
    std::atomic<std::int64_t> overruns{0}, missed{0};
    std::atomic<bool> fifo{false};
    FixedHistogram haptic_tick_ms(0.001, 100000);  // written by the haptic thread only, read after it ends
    if (o.realtime_priority) m.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    std::thread haptic_thread([&] {
        if (o.realtime_priority) {
            sched_param p{};
            p.sched_priority = 80;
            fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
        }
        const double spin_s = std::clamp(o.haptic_spin_s, 0.0, 0.9 * period);
        TraceRow row{};
        FixedHistogram& deviation = haptic.period_deviation_ms();
        FixedHistogram& tick_ms = haptic_tick_ms;
        double deadline = now_s() + period, previous = -1.0;
        while (!stop_haptic.load(std::memory_order_relaxed)) {
            sleep_until_s(deadline - spin_s);
            double start = now_s();
            while (start < deadline) start = now_s();
            if (start - deadline > 1e-3) overruns.fetch_add(1, std::memory_order_relaxed);
            if (previous >= 0.0)
                deviation.add(std::fabs(start - previous - period) * 1e3);
            else
                haptic_first_s.store(start, std::memory_order_relaxed);
            previous = start;
            haptic.tick(start, row);
            tick_ms.add((now_s() - start) * 1e3);
            if (!ring.push(row)) ring_dropped.fetch_add(1, std::memory_order_relaxed);
            haptic_last_s.store(start, std::memory_order_relaxed);
            deadline += period;
            const double after = now_s();
            if (after > deadline + period) {  // far behind: skip the deadlines already past
                const auto skip = static_cast<std::int64_t>(std::floor((after - deadline) / period));
                missed.fetch_add(skip, std::memory_order_relaxed);
                deadline += static_cast<double>(skip) * period;
            }
        }
    });

    if (pinned) {
        set_affinity(haptic_thread.native_handle(), cpus - 1, cpus - 1);
        m.haptic_cpu = cpus - 1;
    }

    std::int64_t trace_rows = 0;
    auto drain = [&] {
        ring.drain([&](const TraceRow& row) {
            if (recorder) recorder->trace_row(row);
            ++trace_rows;
        });
        if (recorder) recorder->flush();
    };
    auto live_metrics = [&](double elapsed) {
        PipelineMetrics s = m;
        s.seconds = elapsed;
        s.frames = video.frames();
        s.frames_captured = captured.load();
        s.dropped_frames = dropped.load();
        s.stereo_fps = elapsed > 0 ? s.frames / elapsed : 0.0;
        s.haptic_ticks = haptic.ticks();
        const double span = haptic_last_s.load() - haptic_first_s.load();
        s.haptic_rate_hz = span > 0 && s.haptic_ticks > 1 ? (s.haptic_ticks - 1) / span : 0.0;
        s.haptic_overruns_over_1ms = overruns.load();
        s.max_force_n = haptic.last_force_n();
        s.latency_ms_last = haptic.last_latency_ms();
        s.end_reason = "running";
        return s;
    };

    m.end_reason = "time";
    double next_status = origin + 0.25, next_metrics = origin + 1.0;
    for (;;) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const double t = now_s();
        drain();
        if (o.stop && o.stop->load()) {
            m.end_reason = "interrupted";
            break;
        }
        {
            std::lock_guard lock(error_mutex);
            if (!error.empty()) {
                m.end_reason = "error";
                break;
            }
        }
        if (video_done.load()) {
            m.end_reason = "source_ended";
            break;
        }
        if (t - origin >= o.seconds) break;
        if (o.status && t >= next_status) {
            std::fprintf(o.status, "\r\033[K%s", live_metrics(t - origin).status_line().c_str());
            std::fflush(o.status);
            next_status += 0.25;
        }
        if (recorder && t >= next_metrics) {
            recorder->metrics(live_metrics(t - origin));
            next_metrics += 1.0;
        }
    }
    const double end = now_s();
    stop_video = true;
    frame_sequence.fetch_add(1);
    frame_sequence.notify_all();
    processing.join();
    capture.join();
    stop_haptic = true;
    haptic_thread.join();
    drain();
    if (o.status) {
        std::fprintf(o.status, "\r\033[K");
        std::fflush(o.status);
    }
    {
        std::lock_guard lock(error_mutex);
        m.error = error;
    }
    m.seconds = end - origin;
    m.frames_captured = captured.load();
    m.dropped_frames = dropped.load();
    const double span = haptic_last_s.load() - haptic_first_s.load();
    m.haptic_ticks = haptic.ticks();
    m.haptic_rate_hz = span > 0 && m.haptic_ticks > 1 ? (m.haptic_ticks - 1) / span : 0.0;
    m.haptic_period_p99_dev_ms = haptic.period_deviation_ms().quantile(0.99);
    m.haptic_period_max_dev_ms = haptic.period_deviation_ms().max();
    m.haptic_overruns_over_1ms = overruns.load();
    m.haptic_missed_ticks = missed.load();
    m.haptic_tick_ms_p99 = haptic_tick_ms.quantile(0.99);
    m.haptic_tick_ms_max = haptic_tick_ms.max();
    if (m.memory_locked) munlockall();
    if (pinned && restore_caller) pthread_setaffinity_np(pthread_self(), sizeof caller_cpus, &caller_cpus);
    m.haptic_realtime_priority = fifo.load();
    m.trace_rows = trace_rows;
    m.trace_rows_dropped = ring_dropped.load();
    finish_metrics(m, haptic, video);
    if (recorder) recorder->metrics(m);
    // The frame VSA took last is in the reader's slot of `frames`.
    return collect(std::move(m), haptic, video, frames.read_slot().frame, reliefs);
}

}  // namespace videt::pipeline
