#pragma once
// The handshake of the built-in three-wire device as a test's fake firmware sends it: its
// anchors, limits and drum from default_device_config("three-wire"), 100 counts per mm, 1 mN per
// tension count, a 30 N sensor; and the pseudo-terminal such a firmware sits behind.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "videt/device_core/protocol.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

inline device_core::Handshake three_wire_handshake(std::uint8_t firmware_major, std::uint32_t calibration_id) {
    const WireDeviceConfig c = default_device_config("three-wire");
    device_core::Handshake h;
    h.firmware[0] = firmware_major;
    h.wires = 3;
    h.has_anchors = true;
    h.calibration_id = calibration_id;
    h.counts_per_mm = 100.0f;
    h.tension_n_per_count = 0.001f;
    h.tension_sensor_max_n = 30.0f;
    h.torque_max_nm = static_cast<float>(c.motor.torque_limit_nm);
    h.tension_min_n = static_cast<float>(c.tension_min_n);
    h.tension_max_n = static_cast<float>(c.tension_max_n);
    h.drum_radius_mm = static_cast<float>(c.drum_radius_mm);
    for (int w = 0; w < 3; ++w)
        for (int a = 0; a < 3; ++a) h.anchors_mm[w][a] = static_cast<float>(c.anchors_mm[w][a]);
    return h;
}

// A pseudo-terminal's master end, non-blocking, for a fake device: the host opens path.
struct PseudoTerminal {
    int master = -1;
    std::string path;
    PseudoTerminal() {
        master = ::posix_openpt(O_RDWR | O_NOCTTY);
        ::grantpt(master);
        ::unlockpt(master);
        path = ::ptsname(master);
        ::fcntl(master, F_SETFL, O_NONBLOCK);
    }
    ~PseudoTerminal() { ::close(master); }
    PseudoTerminal(const PseudoTerminal&) = delete;
    PseudoTerminal& operator=(const PseudoTerminal&) = delete;
};

}  // namespace videt::haptics
