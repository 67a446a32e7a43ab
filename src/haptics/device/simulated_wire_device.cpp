// The simulated wire device: actuators per wire, the cable forces on the thimble, sensors.
#include "videt/haptics/device/simulated_wire_device.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {
namespace {

double quantise(double value, double step) { return step > 0.0 ? std::round(value / step) * step : value; }

}  // namespace

SimulatedWireDevice::SimulatedWireDevice(const WireDeviceConfig& device, std::uint64_t seed)
    : config_(device), noise_(seed) {
    wires_.reserve(static_cast<std::size_t>(device.wire_count));
    for (int k = 0; k < device.wire_count; ++k) wires_.emplace_back(device);
    const Vec3 neutral = device.home_mm - device.anchors_mm[0];
    gimbal_axis_ = neutral.norm() > 1e-9 ? Vec3(neutral.normalized()) : Vec3(-Vec3::UnitZ());
    const Vec3 helper = std::abs(gimbal_axis_.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    gimbal_e2_ = gimbal_axis_.cross(helper).normalized();
    gimbal_e1_ = gimbal_e2_.cross(gimbal_axis_).normalized();
    reset(device.home_mm, device.tension_min_n);
}

void SimulatedWireDevice::reset(const Vec3& thimble_mm, double tension_n) {
    thimble_mm_ = thimble_mm;
    time_s_ = 0.0;
    wire_lengths_and_directions(config_, thimble_mm, length_mm_, directions_);
    cable_force_n_ = Vec3::Zero();
    for (int k = 0; k < config_.wire_count; ++k) {
        wires_[k].reset(length_mm_[k], tension_n);
        torque_command_nm_[k] = tension_n * config_.drum_radius_m();
        cable_force_n_ += tension_n * directions_.col(k);
    }
}

void SimulatedWireDevice::write_torques(std::span<const double> torque_nm) {
    const double limit = config_.motor.torque_limit_nm;
    for (int k = 0; k < config_.wire_count; ++k) {
        const double v = k < static_cast<int>(torque_nm.size()) ? torque_nm[k] : 0.0;
        torque_command_nm_[k] = std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0;
    }
}

Vec3 SimulatedWireDevice::step(double dt_s, const Vec3& thimble_mm, const Vec3& velocity_mm_s) {
    thimble_mm_ = thimble_mm;
    wire_lengths_and_directions(config_, thimble_mm, length_mm_, directions_);
    cable_force_n_ = Vec3::Zero();
    for (int k = 0; k < config_.wire_count; ++k) {
        const Vec3 u = directions_.col(k);
        const double rate = -u.dot(velocity_mm_s);  // moving toward the anchor shortens the wire
        const double t = wires_[k].step(dt_s, torque_command_nm_[k], length_mm_[k], rate);
        cable_force_n_ += t * u;
    }
    time_s_ += dt_s;
    return cable_force_n_;
}

void SimulatedWireDevice::read(DeviceReadings& out) {
    out.time_s = time_s_;
    const double ea = config_.cable.axial_stiffness_n;
    for (int k = 0; k < config_.wire_count; ++k) {
        const double t = wires_[k].read_tension_n(noise_);
        out.tension_n[k] = t;
        const double free_len = wires_[k].encoder_free_length_mm();
        out.length_mm[k] = config_.stretch_compensation ? free_len * (1.0 + t / ea) : free_len;
    }
    for (int k = config_.wire_count; k < kMaxWires; ++k) {
        out.tension_n[k] = 0.0;
        out.length_mm[k] = 0.0;
    }
    out.has_direction = config_.direction_sensor.fitted;
    if (out.has_direction) {
        const DirectionSensorParams& s = config_.direction_sensor;
        const Vec3 d = -directions_.col(0);  // anchor → thimble
        const double deg = M_PI / 180.0;
        const double along = d.dot(gimbal_axis_);
        double a1 = std::atan2(d.dot(gimbal_e1_), along);
        double a2 = std::atan2(d.dot(gimbal_e2_), along);
        a1 = quantise(a1 + s.noise_deg * deg * noise_.gaussian(), s.resolution_deg * deg);
        a2 = quantise(a2 + s.noise_deg * deg * noise_.gaussian(), s.resolution_deg * deg);
        const Vec3 v = gimbal_axis_ + std::tan(a1) * gimbal_e1_ + std::tan(a2) * gimbal_e2_;
        out.wire1_direction = v.normalized();
    }
}

}  // namespace videt::haptics
