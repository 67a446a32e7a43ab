// The video side of the pipeline: VSA, relief rebuild and publication, the sinks told, recording,
// statistics.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/sides.hpp"

namespace videt::pipeline {
namespace {

// Bad > 1 px of the dense map against the exact disparity (NaN without one).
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

}  // namespace

double clock_now_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ReliefSlot ReliefSlot::make() {
    ReliefSlot s;
    s.model = std::make_shared<relief::ReliefModel>();
    s.surface = std::make_unique<haptics::ReliefSurface>(s.model);
    return s;
}

relief::ReliefParams video_relief_params(const PipelineSettings& o) {
    relief::ReliefParams p = o.relief;
    if (!p.mapping.fixed_range) {
        p.mapping.fixed_range = true;
        p.mapping.disparity_min_px = o.stereo.min_disparity;
        p.mapping.disparity_max_px = o.stereo.max_disparity;
    }
    return p;
}

VideoSide::VideoSide(const PipelineSettings& o, int width, int height, realtime::LatestValue<ReliefSlot>& reliefs,
                     ReliefSinks* sinks, Recorder* recorder, double clock_origin_s)
    : pool_(o.stereo_threads),
      matcher_(o.stereo, width, height, pool_),
      relief_params_(video_relief_params(o)),
      reliefs_(reliefs),
      sinks_(sinks),
      recorder_(recorder),
      record_every_(o.record_every),
      origin_s_(clock_origin_s),
      max_disparity_px_(o.stereo.max_disparity),
      stereo_threads_(o.stereo_threads) {
    stereo_ms_.reserve(1 << 16);
    // One frame of work before the run, on a blank pair: the matcher's buffers and every relief
    // slot's (the haptic side's and the sinks') are sized here, so that no frame of the run
    // allocates (at 640x480 the first rebuild of each slot took 9-13 ms, against 1.6 ms after,
    // and made the first frames' spikes). The slots keep frame -1: none of this is ever published.
    const ImageU8 blank(width, height);
    matcher_.compute(blank, blank, result_);
    for (int i = 0; i < realtime::LatestValue<ReliefSlot>::kSlots; ++i) reliefs_.slot(i).model->rebuild(result_.disparity, relief_params_);
    if (sinks_)
        sinks_->prepare({-1, 0.0, &blank, &result_.disparity, reliefs_.slot(0).model.get(), static_cast<float>(max_disparity_px_)});
}

void VideoSide::process(const FrameSlot& f) {
    const double t0 = clock_now_s();
    matcher_.compute(f.frame.left, f.frame.right, result_);
    const double t1 = clock_now_s();
    ReliefSlot& r = reliefs_.write_slot();
    r.model->rebuild(result_.disparity, relief_params_);
    r.capture_s = f.capture_s;
    r.frame = f.frame.index;
    const double t2 = clock_now_s();
    if (reliefs_.publish()) ++reliefs_unused_;
    // The sinks copy what they need from the published slot, which only this thread rebuilds.
    if (sinks_)
        sinks_->tell({f.frame.index, f.capture_s - origin_s_, &f.frame.left, &result_.disparity, r.model.get(),
                      static_cast<float>(max_disparity_px_)});
    if (frames_ == 0) first_capture_s_ = f.capture_s;
    last_capture_s_ = f.capture_s;
    ++frames_;
    frames_shared_.store(frames_, std::memory_order_relaxed);
    const double stereo_ms = (t1 - t0) * 1e3, relief_ms = (t2 - t1) * 1e3;
    if (stereo_ms_.size() < stereo_ms_.capacity()) stereo_ms_.push_back(stereo_ms);
    relief_ms_sum_ += relief_ms;
    relief_ms_max_ = std::max(relief_ms_max_, relief_ms);
    matched_pixels_ += result_.matched_pixels;
    at_last_disparity_pixels_ += result_.at_last_disparity_pixels;
    saturated_frames_ += result_.saturated();
    const double bad = bad_share(result_.disparity, f.frame.ground_truth_px);
    if (std::isfinite(bad)) {
        bad_sum_ += bad;
        ++scored_;
    }
    if (recorder_) {
        if (record_every_ > 0 && f.frame.index % record_every_ == 0) recorder_->disparity(f.frame.index, result_.disparity);
        recorder_->frame_row(f.frame.index, f.frame.source_time_s, f.capture_s - origin_s_, stereo_ms, relief_ms, bad);
    }
    const double after_ms = (clock_now_s() - t2) * 1e3;
    after_relief_ms_sum_ += after_ms;
    after_relief_ms_max_ = std::max(after_relief_ms_max_, after_ms);
}

void VideoSide::fill(StereoMetrics& m) const {
    m.max_disparity = max_disparity_px_;
    m.stereo_threads = stereo_threads_;
    m.frames = frames_;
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
    m.matched_pixels = matched_pixels_;
    m.at_last_disparity_pixels = at_last_disparity_pixels_;
    m.saturated_frames = saturated_frames_;
    m.frames_scored = scored_;
    m.bad_1px_share_mean = scored_ ? bad_sum_ / scored_ : 0.0;
}

void VideoSide::fill(ReliefMetrics& m) const {
    m.reliefs_unused = reliefs_unused_;
    m.relief_ms_mean = frames_ ? relief_ms_sum_ / frames_ : 0.0;
    m.relief_ms_max = relief_ms_max_;
    m.after_relief_ms_mean = frames_ ? after_relief_ms_sum_ / frames_ : 0.0;
    m.after_relief_ms_max = after_relief_ms_max_;
}

}  // namespace videt::pipeline
