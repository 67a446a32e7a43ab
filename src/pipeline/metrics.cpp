// The metrics' parts as JSON, the source's cost, the status line.
#include "videt/pipeline/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace videt::pipeline {

void SourceCost::fill(SourceMetrics& m) const {
    m.source_ms_mean = ms.mean();
    m.source_ms_p95 = ms.quantile(0.95);
    m.source_ms_max = ms.max();
}

void SourceMetrics::write_json(nlohmann::json& j) const {
    j["source"] = description;
    j["width"] = width;
    j["height"] = height;
    j["frames_captured"] = frames_captured;
    j["dropped_frames"] = dropped_frames;
    j["source_ms_mean"] = source_ms_mean;
    j["source_ms_p95"] = source_ms_p95;
    j["source_ms_max"] = source_ms_max;
}

void StereoMetrics::write_json(nlohmann::json& j) const {
    j["max_disparity"] = max_disparity;
    j["stereo_threads"] = stereo_threads;
    j["frames"] = frames;
    j["stereo_fps"] = stereo_fps;
    j["stereo_ms_mean"] = stereo_ms_mean;
    j["stereo_ms_p95"] = stereo_ms_p95;
    j["stereo_ms_max"] = stereo_ms_max;
    j["matched_pixels"] = matched_pixels;
    j["at_last_disparity_pixels"] = at_last_disparity_pixels;
    j["saturated_frames"] = saturated_frames;
    j["frames_scored"] = frames_scored;
    j["bad_1px_share_mean"] = bad_1px_share_mean;
}

void ReliefMetrics::write_json(nlohmann::json& j) const {
    j["relief_ms_mean"] = relief_ms_mean;
    j["relief_ms_max"] = relief_ms_max;
    j["after_relief_ms_mean"] = after_relief_ms_mean;
    j["after_relief_ms_max"] = after_relief_ms_max;
    j["reliefs_unused"] = reliefs_unused;
    nlohmann::json told = nlohmann::json::array();
    for (const SinkMetrics& s : sinks) told.push_back({{"name", s.name}, {"reliefs", s.reliefs}, {"dropped", s.dropped}});
    j["relief_sinks"] = std::move(told);
}

void HapticLoopMetrics::write_json(nlohmann::json& j) const {
    j["latency_samples"] = latency_samples;
    j["latency_ms_p50"] = latency_ms_p50;
    j["latency_ms_p95"] = latency_ms_p95;
    j["latency_ms_max"] = latency_ms_max;
    j["latency_ms_last"] = latency_ms_last;
    j["haptic_ticks"] = haptic_ticks;
    j["haptic_rate_hz"] = haptic_rate_hz;
    j["haptic_period_p99_dev_ms"] = haptic_period_p99_dev_ms;
    j["haptic_period_max_dev_ms"] = haptic_period_max_dev_ms;
    j["haptic_overruns_over_1ms"] = haptic_overruns_over_1ms;
    j["haptic_overruns_host"] = haptic_overruns_host;
    j["haptic_overruns_own"] = haptic_overruns_own;
    j["haptic_missed_ticks"] = haptic_missed_ticks;
    j["haptic_tick_ms_p99"] = haptic_tick_ms_p99;
    j["haptic_tick_ms_max"] = haptic_tick_ms_max;
    j["haptic_realtime_priority"] = haptic_realtime_priority;
    j["memory_locked"] = memory_locked;
    j["haptic_cpu"] = haptic_cpu;
    j["contact_share"] = contact_share;
    j["rms_z_error_mm"] = rms_z_error_mm;
    j["max_force_n"] = max_force_n;
    j["max_force_rate_n_per_s"] = max_force_rate_n_per_s;
    j["max_commanded_force_n"] = max_commanded_force_n;
    j["tension_min_n"] = tension_min_n;
    j["tension_max_n"] = tension_max_n;
    j["tension_mean_n"] = tension_mean_n;
    j["true_tension_min_n"] = true_tension_min_n;
    j["true_tension_max_n"] = true_tension_max_n;
    j["safety_trips"] = safety_trips;
    j["setpoint_min_n"] = setpoint_min_n;
    j["setpoint_max_n"] = setpoint_max_n;
    j["tension_limits_n"] = {tension_limit_min_n, tension_limit_max_n};
    j["trace_rows"] = trace_rows;
    j["trace_rows_dropped"] = trace_rows_dropped;
}

void ViewerMetrics::write_json(nlohmann::json& j) const {
    if (viewer_url.empty()) return;
    j["viewer_url"] = viewer_url;
    j["viewer_clients_max"] = viewer_clients_max;
    j["viewer_frames_sent"] = viewer_frames_sent;
    j["viewer_frames_dropped"] = viewer_frames_dropped;
    j["viewer_bytes_sent"] = viewer_bytes_sent;
    j["viewer_control_accepted"] = viewer_control_accepted;
    j["viewer_control_rejected"] = viewer_control_rejected;
    j["viewer_control_errors"] = viewer_control_errors;
    j["viewer_api_errors"] = viewer_api_errors;
    j["viewer_encode_ms_mean"] = viewer_encode_ms_mean;
    j["viewer_encode_cpu_ms_mean"] = viewer_encode_cpu_ms_mean;
}

std::string PipelineMetrics::to_json(int indent) const {
    nlohmann::json j = {
        {"clock", clock},
        {"end_reason", end_reason},
        {"seconds", seconds},
    };
    if (!error.empty()) j["error"] = error;
    source.write_json(j);
    stereo.write_json(j);
    relief.write_json(j);
    haptic.write_json(j);
    if (device_link) {
        j["device_frames_received"] = device_frames_received;
        j["device_crc_errors"] = device_crc_errors;
        j["device_missed_states"] = device_missed_states;
        j["device_stale_reads"] = device_stale_reads;
        j["device_longest_gap_ms"] = device_longest_gap_ms;
        j["device_session_restarts"] = device_session_restarts;
        j["device_rejected_readings"] = device_rejected_readings;
        j["device_round_trip_ms_p50"] = device_round_trip_ms_p50;
        j["device_round_trip_ms_p99"] = device_round_trip_ms_p99;
    }
    viewer.write_json(j);
    return j.dump(indent);
}

std::string PipelineMetrics::status_line() const {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%5.1f s | stereo %5.1f fps, %lld dropped | latency %5.1f ms | haptic %6.1f Hz, %lld overruns > 1 ms "
                  "| force %.2f N",
                  seconds, stereo.stereo_fps, static_cast<long long>(source.dropped_frames), haptic.latency_ms_last,
                  haptic.haptic_rate_hz, static_cast<long long>(haptic.haptic_overruns_over_1ms), haptic.max_force_n);
    return line;
}

}  // namespace videt::pipeline
