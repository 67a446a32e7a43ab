// Tension PID per wire with feed-forward, derivative on measurement and anti-windup.
#include "videt/haptics/control/tension_controller.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {

TensionController::TensionController(const WireDeviceConfig& d)
    : wire_count_(d.wire_count), pid_(d.pid), t_min_(d.tension_min_n), t_max_(d.tension_max_n),
      radius_m_(d.drum_radius_m()), torque_limit_(d.motor.torque_limit_nm), period_s_(d.control_period_s()),
      derivative_alpha_(1.0 - std::exp(-2.0 * M_PI * d.pid.derivative_cutoff_hz * d.control_period_s())),
      prefilter_a_(1.0 - std::exp(-2.0 * M_PI * d.pid.setpoint_filter_hz * d.control_period_s())) {
    reset();
}

void TensionController::reset() {
    integral_n_.fill(0.0);
    previous_measured_n_.fill(0.0);
    filtered_rate_n_s_.fill(0.0);
    primed_.fill(false);
    prefilter_primed_.fill(false);
}

void TensionController::update(const PerWire& setpoint_n, const PerWire& measured_n, PerWire& torque_nm,
                               PerWire& used_setpoint_n) {
    for (int k = 0; k < wire_count_; ++k) {
        const double sp = std::isfinite(setpoint_n[k]) ? std::clamp(setpoint_n[k], t_min_, t_max_) : t_min_;
        used_setpoint_n[k] = sp;
        const double meas = measured_n[k];
        if (!prefilter_primed_[k]) {
            // Start the prefilter where the wire is (or at the set-point if unmeasured).
            prefilter_primed_[k] = true;
            stage1_n_[k] = stage2_n_[k] = std::isfinite(meas) ? std::clamp(meas, t_min_, t_max_) : sp;
        }
        // Two cascaded first-order stages: a critically damped second-order prefilter.
        stage1_n_[k] += prefilter_a_ * (sp - stage1_n_[k]);
        stage2_n_[k] += prefilter_a_ * (stage1_n_[k] - stage2_n_[k]);
        const double ref = stage2_n_[k];
        const double ff = pid_.feedforward ? ref : 0.0;
        if (!std::isfinite(meas)) {
            integral_n_[k] = 0.0;
            filtered_rate_n_s_[k] = 0.0;
            primed_[k] = false;
            torque_nm[k] = std::clamp(radius_m_ * ff, -torque_limit_, torque_limit_);
            continue;
        }
        if (!primed_[k]) {
            previous_measured_n_[k] = meas;
            filtered_rate_n_s_[k] = 0.0;
            primed_[k] = true;
        }
        const double rate = (meas - previous_measured_n_[k]) / period_s_;
        previous_measured_n_[k] = meas;
        filtered_rate_n_s_[k] += derivative_alpha_ * (rate - filtered_rate_n_s_[k]);
        const double error = ref - meas;
        const double pd = ff + pid_.kp * error - pid_.kd_s * filtered_rate_n_s_[k];
        // Conditional integration: do not wind further into a saturated output.
        const double candidate = std::clamp(integral_n_[k] + pid_.ki_per_s * error * period_s_,
                                            -pid_.integral_limit_n, pid_.integral_limit_n);
        const double raw_torque = radius_m_ * (pd + candidate);
        const bool saturated_high = raw_torque > torque_limit_ && error > 0.0;
        const bool saturated_low = raw_torque < -torque_limit_ && error < 0.0;
        if (!saturated_high && !saturated_low) integral_n_[k] = candidate;
        torque_nm[k] = std::clamp(radius_m_ * (pd + integral_n_[k]), -torque_limit_, torque_limit_);
    }
    for (int k = wire_count_; k < kMaxWires; ++k) {
        torque_nm[k] = 0.0;
        used_setpoint_n[k] = 0.0;
    }
}

}  // namespace videt::haptics
