// A device link's metrics as JSON (device_link_metrics.hpp).
#include "videt/haptics/device/device_link_metrics.hpp"

#include <nlohmann/json.hpp>

namespace videt::haptics {

void DeviceLinkMetrics::write_json(nlohmann::json& object) const {
    object["device_frames_received"] = frames_received;
    object["device_crc_errors"] = crc_errors;
    object["device_missed_states"] = missed_states;
    object["device_stale_reads"] = stale_reads;
    object["device_longest_gap_ms"] = longest_gap_ms;
    object["device_session_restarts"] = session_restarts;
    object["device_rejected_readings"] = rejected_readings;
    object["device_round_trip_ms_p50"] = round_trip_ms_p50;
    object["device_round_trip_ms_p99"] = round_trip_ms_p99;
}

}  // namespace videt::haptics
