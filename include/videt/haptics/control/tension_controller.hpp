#pragma once
// TensionController: one PID per wire that turns a tension set-point (N) and the measured
// tension (N) into a motor torque (N·m), at the control rate (paper §3: tension is the
// set-point, motor torque the input) — the device core's TensionLoop (device_core/
// tension_loop.hpp, where the algorithm is written out) in double, with the gains, limits and
// rates of a WireDeviceConfig. A device that closes its tension loop itself runs the same loop
// in float. Never allocates.
#include "videt/device_core/tension_loop.hpp"
#include "videt/haptics/common.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

// The loop's parameters for a device: its limits, gains and per-period filter coefficients.
device_core::TensionLoopParams<double> tension_loop_params(const WireDeviceConfig& device);

class TensionController {
public:
    explicit TensionController(const WireDeviceConfig& device);

    // Clears integrators and derivative filters; the next measurement starts the derivative.
    void reset() { loop_.reset(); }

    // One control tick. `setpoint_n` and `measured_n` per wire; writes `torque_nm` per wire and
    // the set-points actually used (after clamping) into `used_setpoint_n`.
    void update(const PerWire& setpoint_n, const PerWire& measured_n, PerWire& torque_nm, PerWire& used_setpoint_n) {
        loop_.update(setpoint_n.data(), measured_n.data(), torque_nm.data(), used_setpoint_n.data());
    }

    int wire_count() const { return loop_.params().wires; }

private:
    device_core::TensionLoop<double, kMaxWires> loop_;
};

}  // namespace videt::haptics
