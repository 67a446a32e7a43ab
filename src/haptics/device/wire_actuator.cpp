// Motor, drum, cable and sensors of one wire, integrated by semi-implicit Euler.
#include "videt/haptics/device/wire_actuator.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {

WireActuator::WireActuator(const WireDeviceConfig& d)
    : radius_mm_(d.drum_radius_mm), inertia_(d.motor.rotor_inertia_kg_m2), viscous_(d.motor.viscous_friction_nm_s_per_rad),
      coulomb_(d.motor.coulomb_friction_nm), torque_limit_(d.motor.torque_limit_nm), ea_n_(d.cable.axial_stiffness_n),
      damping_(d.cable.damping_n_s_per_mm), sensor_noise_n_(d.tension_sensor.noise_n),
      sensor_resolution_n_(d.tension_sensor.resolution_n), sensor_cutoff_hz_(d.tension_sensor.bandwidth_hz),
      counts_per_rev_(d.encoder.counts_per_rev) {}

void WireActuator::reset(double length_mm, double tension_n) {
    angle_rad_ = 0.0;
    speed_rad_s_ = 0.0;
    tension_n = std::max(tension_n, 0.0);
    // EA · (L − l) / l = T  ⇒  l = L / (1 + T / EA).
    reference_length_mm_ = length_mm / (1.0 + tension_n / ea_n_);
    tension_n_ = tension_n;
    filtered_tension_n_ = tension_n;
    applied_torque_nm_ = tension_n * radius_mm_ * 1e-3;
}

double WireActuator::step(double dt_s, double torque_command_nm, double length_mm, double length_rate_mm_s) {
    const double r_m = radius_mm_ * 1e-3;
    const double torque = std::isfinite(torque_command_nm) ? std::clamp(torque_command_nm, -torque_limit_, torque_limit_) : 0.0;
    applied_torque_nm_ = torque;
    // Motor: J ω' = τ − r T − b ω − τc sgn(ω), with sticking when the drive cannot beat τc.
    const double drive = torque - r_m * tension_n_ - viscous_ * speed_rad_s_;
    double speed = speed_rad_s_;
    if (speed == 0.0) {
        if (std::abs(drive) > coulomb_) speed = dt_s / inertia_ * (drive - std::copysign(coulomb_, drive));
    } else {
        const double next = speed + dt_s / inertia_ * (drive - std::copysign(coulomb_, speed));
        speed = (next > 0.0) == (speed > 0.0) ? next : 0.0;  // friction stops, never reverses
    }
    speed_rad_s_ = speed;
    angle_rad_ += speed * dt_s;
    // Cable: Kelvin–Voigt spring on the stretch L − l, slack (zero) when it would push.
    const double free_len = std::max(reference_length_mm_ - radius_mm_ * angle_rad_, 1e-3);
    const double stretch_mm = length_mm - free_len;
    const double stretch_rate_mm_s = length_rate_mm_s + radius_mm_ * speed;
    double tension = 0.0;
    if (stretch_mm > 0.0) tension = std::max(0.0, ea_n_ * stretch_mm / free_len + damping_ * stretch_rate_mm_s);
    tension_n_ = tension;
    // Sensor front end: first-order low-pass, exact discretisation.
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * sensor_cutoff_hz_ * dt_s);
    filtered_tension_n_ += alpha * (tension - filtered_tension_n_);
    return tension;
}

std::int64_t WireActuator::encoder_counts() const {
    return static_cast<std::int64_t>(std::floor(angle_rad_ * counts_per_rev_ / (2.0 * M_PI)));
}

double WireActuator::encoder_free_length_mm() const {
    const double angle = (static_cast<double>(encoder_counts()) + 0.5) * 2.0 * M_PI / counts_per_rev_;
    return reference_length_mm_ - radius_mm_ * angle;
}

double WireActuator::read_tension_n(NoiseSource& noise) const {
    double v = filtered_tension_n_ + sensor_noise_n_ * noise.gaussian();
    if (sensor_resolution_n_ > 0.0) v = std::round(v / sensor_resolution_n_) * sensor_resolution_n_;
    return std::max(v, 0.0);
}

}  // namespace videt::haptics
