#pragma once
// WireActuator: the simulated physics of one actuated wire — DC motor (rotor inertia, viscous
// and Coulomb friction, torque limit) turning a drum that winds the cable; the cable a spring
// of stiffness EA / free length that cannot push, with internal damping; a tension sensor
// (first-order low-pass, Gaussian noise, quantisation) and a shaft encoder (whole counts).
// Sign convention: positive motor torque and angle wind the cable in (shorten the free length).
// Units: mm, N, s; torque N·m, angle rad.
#include <cstdint>

#include "videt/haptics/device/random.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

class WireActuator {
public:
    explicit WireActuator(const WireDeviceConfig& device);

    // Motor at rest, encoder at zero, the cable `length_mm` long between drum and thimble and
    // stretched to carry `tension_n` (the state after homing).
    void reset(double length_mm, double tension_n);

    // Advances the motor, cable and sensor filter by dt_s under `torque_command_nm` (clamped
    // to ±torque_limit; a non-finite command counts as 0), with the wire between anchor and
    // thimble `length_mm` long and lengthening at `length_rate_mm_s`. Returns the tension (N).
    double step(double dt_s, double torque_command_nm, double length_mm, double length_rate_mm_s);

    double tension_n() const { return tension_n_; }        // true cable tension, ≥ 0
    double motor_angle_rad() const { return angle_rad_; }
    double motor_speed_rad_s() const { return speed_rad_s_; }
    double applied_torque_nm() const { return applied_torque_nm_; }  // after the limit
    double free_length_mm() const { return reference_length_mm_ - radius_mm_ * angle_rad_; }

    // What the sensors report.
    std::int64_t encoder_counts() const;
    // Free cable length from the encoder (mid-count), mm.
    double encoder_free_length_mm() const;
    // Low-passed tension plus noise, quantised (never negative).
    double read_tension_n(NoiseSource& noise) const;

private:
    double radius_mm_, inertia_, viscous_, coulomb_, torque_limit_;
    double ea_n_, damping_;
    double sensor_noise_n_, sensor_resolution_n_, sensor_cutoff_hz_;
    int counts_per_rev_;
    double reference_length_mm_ = 0.0;  // free length at angle 0
    double angle_rad_ = 0.0, speed_rad_s_ = 0.0;
    double tension_n_ = 0.0;
    double filtered_tension_n_ = 0.0;
    double applied_torque_nm_ = 0.0;
};

}  // namespace videt::haptics
