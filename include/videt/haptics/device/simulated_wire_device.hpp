#pragma once
// SimulatedWireDevice: a WireDevice whose motors, cables and sensors are simulated
// (WireActuator per wire) around a thimble whose motion the caller integrates (the virtual
// user's finger). The caller alternates step() at the physics rate with read()/write_torques()
// at the control rate; torques are held between writes (zero-order hold).
//
// Sensors as read(): encoder free length, corrected for the cable stretch measured by the
// tension sensor (length = l · (1 + T_meas / EA)) when stretch_compensation is on; tension
// sensors as WireActuator; the direction sensor of wire 1 (one-wire device) as a two-axis
// gimbal whose neutral axis points from the anchor to the home position: the two angles of the
// wire about that axis each read true + N(0, noise_deg²), quantised to resolution_deg.
// Deterministic for a seed.
#include <cstdint>
#include <span>
#include <vector>

#include "videt/haptics/device/random.hpp"
#include "videt/haptics/device/wire_actuator.hpp"
#include "videt/haptics/device/wire_device.hpp"
#include "videt/haptics/device/wire_geometry.hpp"

namespace videt::haptics {

class SimulatedWireDevice final : public WireDevice {
public:
    SimulatedWireDevice(const WireDeviceConfig& device, std::uint64_t seed);

    const WireDeviceConfig& config() const override { return config_; }
    void read(DeviceReadings& out) override;
    void write_torques(std::span<const double> torque_nm) override;

    // Homing: thimble at `thimble_mm`, every cable carrying `tension_n`, motors at rest and
    // holding that tension, encoders zeroed, clock at 0.
    void reset(const Vec3& thimble_mm, double tension_n);

    // Advances every wire by dt_s for a thimble at `thimble_mm` moving at `velocity_mm_s` and
    // returns the net cable force on the thimble (N): Σ tension · direction to anchor.
    Vec3 step(double dt_s, const Vec3& thimble_mm, const Vec3& velocity_mm_s);

    // Ground truth, for evaluation only (a real device has none of it).
    double time_s() const { return time_s_; }
    double true_tension_n(int wire) const { return wires_[wire].tension_n(); }
    const WireActuator& actuator(int wire) const { return wires_[wire]; }
    const Vec3& true_thimble_mm() const { return thimble_mm_; }
    const Vec3& cable_force_n() const { return cable_force_n_; }

private:
    WireDeviceConfig config_;
    std::vector<WireActuator> wires_;  // sized once, at construction
    NoiseSource noise_;
    PerWire torque_command_nm_{};
    PerWire length_mm_{};
    WireDirections directions_ = WireDirections::Zero();
    Vec3 thimble_mm_ = Vec3::Zero();
    Vec3 cable_force_n_ = Vec3::Zero();
    double time_s_ = 0.0;
    // Direction-sensor gimbal: neutral axis and the two tilt axes.
    Vec3 gimbal_axis_ = -Vec3::UnitZ(), gimbal_e1_ = Vec3::UnitX(), gimbal_e2_ = Vec3::UnitY();
};

}  // namespace videt::haptics
