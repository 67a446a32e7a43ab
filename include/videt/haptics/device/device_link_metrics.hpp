#pragma once
// DeviceLinkMetrics: what a real device's link counted over a run — the part of a run's metrics
// that the device reports itself (WireDevice::link_metrics). A simulated device has no link and
// reports none. Counts are whole frames, states or reads; times are ms.
#include <cstdint>

#include <nlohmann/json_fwd.hpp>

namespace videt::haptics {

struct DeviceLinkMetrics {
    std::int64_t frames_received = 0;    // valid frames from the device
    std::int64_t crc_errors = 0;         // frames that failed their CRC
    std::int64_t missed_states = 0;      // states the device numbered that never arrived intact
    std::int64_t stale_reads = 0;        // haptic ticks whose newest state was older than 2 periods
    double longest_gap_ms = 0.0;         // the longest time between two states received
    std::int64_t session_restarts = 0;   // new hellos after the device's watchdog tripped
    std::int64_t rejected_readings = 0;  // states whose readings failed the range checks
    double round_trip_ms_p50 = 0.0, round_trip_ms_p99 = 0.0;  // command → state that echoes it

    // Adds the metrics to `object` (a JSON object) as device_frames_received, device_crc_errors,
    // device_missed_states, device_stale_reads, device_longest_gap_ms, device_session_restarts,
    // device_rejected_readings, device_round_trip_ms_p50 and device_round_trip_ms_p99.
    void write_json(nlohmann::json& object) const;
};

}  // namespace videt::haptics
