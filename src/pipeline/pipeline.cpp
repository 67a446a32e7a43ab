// The pipeline: checks, the virtual user's path, the two sides, then the simulated or real clock.
#include "videt/pipeline/pipeline.hpp"

#include <cmath>
#include <string>

#include "pipeline/recorder.hpp"
#include "pipeline/sides.hpp"
#include "videt/error.hpp"
#include "videt/haptics/device_registry.hpp"
#include "videt/haptics/user/exploration_path.hpp"

namespace videt::pipeline {
namespace {

using haptics::Vec2;
using haptics::Vec3;

// The model the source's views make, flat (for its extents).
relief::ReliefModel relief_shape(const PipelineOptions& o, int width, int height) {
    return relief::ReliefModel::build(ImageF32(width, height, 1, static_cast<float>(o.stereo.max_disparity)),
                                      video_relief_params(o));
}

void check_options(const PipelineOptions& o, const StereoSource& source) {
    if (!(o.seconds > 0.0) || !std::isfinite(o.seconds) || o.seconds > haptics::kMaxSessionSeconds)
        throw ParameterError("PipelineOptions::seconds",
                             "must be in (0, " + std::to_string(static_cast<long>(haptics::kMaxSessionSeconds)) + "] s");
    if (o.stereo_threads < 1 || o.stereo_threads > 64)
        throw ParameterError("PipelineOptions::stereo_threads", "must be in [1, 64]");
    if (o.hardware && o.clock != ClockMode::real_time)
        throw ParameterError("PipelineOptions::clock", "a real device runs on the real clock only");
    if (o.record_every < 0)
        throw ParameterError("PipelineOptions::record_every", "must be >= 0 (0: no disparity frames)");
    o.user.validate();
    o.relief.validate();
    try {  // views the matcher cannot take are the source's fault, and named so
        o.stereo.validate(source.width(), source.height());
    } catch (const ParameterError&) {
        throw;
    } catch (const Error& e) {
        throw Error(source.description() + ": " + e.what());
    }
    const int step = o.relief.step_px;
    const std::int64_t grid = std::int64_t{(source.width() - 1) / step + 1} * ((source.height() - 1) / step + 1);
    if (grid > relief::kMaxReliefGridPoints)
        throw Error(source.description() + ": its views make a relief of " + std::to_string(grid) +
                    " grid points, more than the limit of " + std::to_string(relief::kMaxReliefGridPoints));
    haptics::validate(o.device, "PipelineOptions::device");
    haptics::check_device(o.device, "PipelineOptions::device");
}

}  // namespace

haptics::ExplorationPath exploration_path(const PipelineOptions& o, int width, int height) {
    const relief::ReliefModel shape = relief_shape(o, width, height);
    const double ex = shape.extent_x_mm(), ey = shape.extent_y_mm(), m = o.margin_mm;
    if (o.path.rfind("row:", 0) == 0) {
        const std::string fraction = o.path.substr(4);
        std::size_t used = 0;
        double f = -1.0;
        try {
            f = std::stod(fraction, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != fraction.size() || !(f >= 0.0 && f <= 1.0))
            throw ParameterError("PipelineOptions::path", o.path + ": expected row:F with F in [0, 1]");
        const double y = ey * (1.0 - f);
        return haptics::ExplorationPath::line({m, y}, {ex - m, y});
    }
    return haptics::ExplorationPath::parse(o.path, m, m, ex - m, ey - m, 20.0, "PipelineOptions::path");
}

void check_exploration_path(const PipelineOptions& o, const haptics::ExplorationPath& path) {
    const Vec3& lo = o.device.workspace_min_mm;
    const Vec3& hi = o.device.workspace_max_mm;
    for (const Vec2& p : path.points())
        if (p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y())
            throw ParameterError("PipelineOptions::path", "point (" + std::to_string(p.x()) + ", " +
                                                              std::to_string(p.y()) +
                                                              ") mm lies outside the workspace of device " + o.device.name);
    if (o.relief.height_mm + kStartAboveReliefMm > hi.z())
        throw ParameterError("PipelineOptions::device",
                             o.device.name + ": the relief (" + std::to_string(o.relief.height_mm) +
                                 " mm high) and the finger's start above it do not fit under the workspace top (" +
                                 std::to_string(hi.z()) + " mm)");
}

PipelineResult run_simulated(StereoSource& source, const PipelineOptions& o, PipelineMetrics m,
                             const haptics::ExplorationPath& path, Recorder* recorder) {
    const double period = o.device.control_period_s();
    const auto total_ticks = static_cast<std::int64_t>(std::llround(o.seconds / period));
    realtime::LatestValue<ReliefSlot> reliefs(&ReliefSlot::make);
    HapticSide haptic(o, reliefs, path, total_ticks);
    VideoSide video(o, source.width(), source.height(), reliefs, recorder, 0.0);
    FrameSlot frame;
    SourceCost source_cost;  // measured on the machine's clock, whatever the run's
    const double frame_period = 1.0 / source.frame_rate_hz();
    double next_frame_s = 0.0;
    m.end_reason = "time";
    haptics::TraceRow row;
    std::int64_t k = 0;
    try {
        for (; k < total_ticks && m.end_reason == "time"; ++k) {
            // Frame k is captured at k / rate; its relief is in place for the first tick at or after.
            const double t = static_cast<double>(k) * period;
            while (next_frame_s <= t + 1e-9) {
                const double asked_s = clock_now_s();
                if (!source.next(frame.frame)) {
                    m.end_reason = "source_ended";
                    break;
                }
                source_cost.ms.add((clock_now_s() - asked_s) * 1e3);
                frame.capture_s = next_frame_s;
                ++m.frames_captured;
                video.process(frame);
                next_frame_s += frame_period;
            }
            if (m.end_reason == "time" && o.stop && o.stop->load()) m.end_reason = "interrupted";
            if (m.end_reason != "time") break;
            haptic.tick(t, row);
            if (recorder) recorder->trace_row(row);
            if (o.view && k % kLiveViewTickStride == 0) o.view->haptic(row);
        }
    } catch (const Error& e) {
        m.end_reason = "error";
        m.error = e.what();
    }
    m.seconds = static_cast<double>(k) * period;
    source_cost.fill(m);
    m.haptic_rate_hz = o.device.control_rate_hz;
    fill_metrics(m, haptic, video);
    m.trace_rows = m.haptic_ticks;
    if (recorder) {
        recorder->flush();
        recorder->metrics(m);
    }
    return collect_result(std::move(m), haptic, video, frame.frame, reliefs);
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
    const haptics::ExplorationPath path = exploration_path(o, source.width(), source.height());
    if (!o.hardware) check_exploration_path(o, path);  // a real device: a real finger
    std::unique_ptr<Recorder> recorder;
    if (!o.record_dir.empty()) recorder = std::make_unique<Recorder>(o.record_dir, o.device.wire_count);
    if (o.view) {
        LiveRunInfo info;
        info.device = &o.device;
        info.relief_width_mm = relief_shape(o, source.width(), source.height()).extent_x_mm();
        info.relief_height_mm = o.relief.height_mm;
        info.duration_s = o.seconds;
        info.simulated_user = o.hardware == nullptr;
        o.view->begin(info);
    }
    PipelineResult r = o.clock == ClockMode::simulated ? run_simulated(source, o, std::move(m), path, recorder.get())
                                                       : run_real_time(source, o, std::move(m), path, recorder.get());
    if (o.view) o.view->end(r.metrics);
    return r;
}

}  // namespace videt::pipeline
