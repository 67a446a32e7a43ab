// Histogram quantiles and the metrics' JSON and status line.
#include "videt/pipeline/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace videt::pipeline {

void SourceCost::fill(PipelineMetrics& m) const {
    m.source_ms_mean = ms.mean();
    m.source_ms_p95 = ms.quantile(0.95);
    m.source_ms_max = ms.max();
}

std::string PipelineMetrics::to_json(int indent) const {
    nlohmann::json j = {
        {"source", source},
        {"clock", clock},
        {"end_reason", end_reason},
        {"width", width},
        {"height", height},
        {"max_disparity", max_disparity},
        {"stereo_threads", stereo_threads},
        {"seconds", seconds},
        {"frames_captured", frames_captured},
        {"frames", frames},
        {"dropped_frames", dropped_frames},
        {"reliefs_unused", reliefs_unused},
        {"stereo_fps", stereo_fps},
        {"stereo_ms_mean", stereo_ms_mean},
        {"stereo_ms_p95", stereo_ms_p95},
        {"stereo_ms_max", stereo_ms_max},
        {"relief_ms_mean", relief_ms_mean},
        {"relief_ms_max", relief_ms_max},
        {"source_ms_mean", source_ms_mean},
        {"source_ms_p95", source_ms_p95},
        {"source_ms_max", source_ms_max},
        {"after_relief_ms_mean", after_relief_ms_mean},
        {"after_relief_ms_max", after_relief_ms_max},
        {"latency_samples", latency_samples},
        {"latency_ms_p50", latency_ms_p50},
        {"latency_ms_p95", latency_ms_p95},
        {"latency_ms_max", latency_ms_max},
        {"latency_ms_last", latency_ms_last},
        {"haptic_ticks", haptic_ticks},
        {"haptic_rate_hz", haptic_rate_hz},
        {"haptic_period_p99_dev_ms", haptic_period_p99_dev_ms},
        {"haptic_period_max_dev_ms", haptic_period_max_dev_ms},
        {"haptic_overruns_over_1ms", haptic_overruns_over_1ms},
        {"haptic_overruns_host", haptic_overruns_host},
        {"haptic_overruns_own", haptic_overruns_own},
        {"haptic_missed_ticks", haptic_missed_ticks},
        {"haptic_tick_ms_p99", haptic_tick_ms_p99},
        {"haptic_tick_ms_max", haptic_tick_ms_max},
        {"haptic_realtime_priority", haptic_realtime_priority},
        {"memory_locked", memory_locked},
        {"haptic_cpu", haptic_cpu},
        {"contact_share", contact_share},
        {"rms_z_error_mm", rms_z_error_mm},
        {"max_force_n", max_force_n},
        {"max_force_rate_n_per_s", max_force_rate_n_per_s},
        {"max_commanded_force_n", max_commanded_force_n},
        {"tension_min_n", tension_min_n},
        {"tension_max_n", tension_max_n},
        {"tension_mean_n", tension_mean_n},
        {"true_tension_min_n", true_tension_min_n},
        {"true_tension_max_n", true_tension_max_n},
        {"safety_trips", safety_trips},
        {"setpoint_min_n", setpoint_min_n},
        {"setpoint_max_n", setpoint_max_n},
        {"tension_limits_n", {tension_limit_min_n, tension_limit_max_n}},
        {"trace_rows", trace_rows},
        {"trace_rows_dropped", trace_rows_dropped},
        {"matched_pixels", matched_pixels},
        {"at_last_disparity_pixels", at_last_disparity_pixels},
        {"saturated_frames", saturated_frames},
        {"frames_scored", frames_scored},
        {"bad_1px_share_mean", bad_1px_share_mean},
    };
    if (!error.empty()) j["error"] = error;
    if (device_link) device_link->write_json(j);
    if (!viewer_url.empty()) {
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
    return j.dump(indent);
}

std::string PipelineMetrics::status_line() const {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%5.1f s | stereo %5.1f fps, %lld dropped | latency %5.1f ms | haptic %6.1f Hz, %lld overruns > 1 ms "
                  "| force %.2f N",
                  seconds, stereo_fps, static_cast<long long>(dropped_frames), latency_ms_last, haptic_rate_hz,
                  static_cast<long long>(haptic_overruns_over_1ms), max_force_n);
    return line;
}

}  // namespace videt::pipeline
