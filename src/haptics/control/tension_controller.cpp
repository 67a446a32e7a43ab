// The tension loop's parameters for a device (the loop itself: device_core/tension_loop.hpp).
#include "videt/haptics/control/tension_controller.hpp"

#include <cmath>

namespace videt::haptics {

device_core::TensionLoopParams<double> tension_loop_params(const WireDeviceConfig& d) {
    device_core::TensionLoopParams<double> p;
    p.wires = d.wire_count;
    p.tension_min_n = d.tension_min_n;
    p.tension_max_n = d.tension_max_n;
    p.drum_radius_m = d.drum_radius_m();
    p.torque_limit_nm = d.motor.torque_limit_nm;
    p.period_s = d.control_period_s();
    p.kp = d.pid.kp;
    p.ki_per_s = d.pid.ki_per_s;
    p.kd_s = d.pid.kd_s;
    p.integral_limit_n = d.pid.integral_limit_n;
    p.feedforward = d.pid.feedforward;
    p.derivative_alpha = 1.0 - std::exp(-2.0 * M_PI * d.pid.derivative_cutoff_hz * d.control_period_s());
    p.prefilter_a = 1.0 - std::exp(-2.0 * M_PI * d.pid.setpoint_filter_hz * d.control_period_s());
    return p;
}

TensionController::TensionController(const WireDeviceConfig& d) : loop_(tension_loop_params(d)) {}

}  // namespace videt::haptics
