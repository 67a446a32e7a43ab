#pragma once
// TensionController: one PID per wire that turns a tension set-point (N) and the measured
// tension (N) into a motor torque (N·m), at the control rate (paper §3: tension is the
// set-point, motor torque the input). Per wire, in tension units:
//     T_ref = prefilter(T_set)  (critically damped, second order, setpoint_filter_hz),
//     u = T_ref (feed-forward) + kp·e + I − kd·d(T_meas)/dt,   e = T_ref − T_meas,
//     I ← clamp(I + ki·e·T, ±integral_limit)   (held while the torque saturates the same way),
//     torque = clamp(r · u, ±torque_limit),
// the derivative taken on the measurement (no kick on set-point steps) through a first-order
// filter. Set-points are clamped to [t_min, t_max] first, whatever the caller asks; a
// non-finite set-point counts as t_min, a non-finite measurement drops that wire to
// feed-forward only and resets its PID. Never allocates.
#include "videt/haptics/common.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

class TensionController {
public:
    explicit TensionController(const WireDeviceConfig& device);

    // Clears integrators and derivative filters; the next measurement starts the derivative.
    void reset();

    // One control tick. `setpoint_n` and `measured_n` per wire; writes `torque_nm` per wire and
    // the set-points actually used (after clamping) into `used_setpoint_n`.
    void update(const PerWire& setpoint_n, const PerWire& measured_n, PerWire& torque_nm, PerWire& used_setpoint_n);

    int wire_count() const { return wire_count_; }

private:
    int wire_count_;
    TensionPidParams pid_;
    double t_min_, t_max_, radius_m_, torque_limit_, period_s_;
    double derivative_alpha_;  // first-order filter coefficient per tick
    double prefilter_a_;       // per-tick coefficient of each of the two cascaded first-order stages
    PerWire stage1_n_{}, stage2_n_{};
    PerWire integral_n_{};
    PerWire previous_measured_n_{};
    PerWire filtered_rate_n_s_{};
    std::array<bool, kMaxWires> primed_{};            // derivative has a previous measurement
    std::array<bool, kMaxWires> prefilter_primed_{};  // prefilter started
};

}  // namespace videt::haptics
