// The simulated wire device and its actuators: the cable cannot push, the encoder and sensors
// report what their models say, the one-wire device never applies a force off its wire, the
// whole device is deterministic for a seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <new>

#include "videt/haptics/control/haptic_controller.hpp"
#include "videt/haptics/device/random.hpp"
#include "videt/haptics/device/simulated_wire_device.hpp"
#include "videt/haptics/contact/surface.hpp"
#include "videt/haptics/device/wire_actuator.hpp"

namespace videt::haptics {
namespace {

TEST(WireDeviceConfig, ADefaultMadeDescriptionHasItsAnchorsAtZero) {
    // Eigen's vectors are not zeroed by default: a description made where memory held anything
    // else must still hold zero anchors, or two of them compare and print differently
    // (PipelineSettings). Made over memory filled with a pattern, so that garbage shows.
    alignas(WireDeviceConfig) unsigned char storage[sizeof(WireDeviceConfig)];
    std::memset(storage, 0x5A, sizeof storage);
    const auto* c = new (storage) WireDeviceConfig;
    for (const Vec3& a : c->anchors_mm) EXPECT_EQ(a, Vec3::Zero());
    c->~WireDeviceConfig();
}

TEST(WireActuator, CableCannotPush) {
    const WireDeviceConfig d = default_device_config("three-wire");
    WireActuator a(d);
    a.reset(300.0, 1.0);
    EXPECT_NEAR(a.tension_n(), 1.0, 1e-9);
    // Thimble moves 1 mm toward the anchor, faster than the idle motor can follow: slack, not push.
    const double t = a.step(1e-5, 0.0, 299.0, -1000.0);
    EXPECT_EQ(t, 0.0);
    EXPECT_GE(a.tension_n(), 0.0);
}

TEST(WireActuator, HoldsTensionUnderFeedForwardTorque) {
    const WireDeviceConfig d = default_device_config("three-wire");
    WireActuator a(d);
    a.reset(300.0, 2.0);
    const double torque = 2.0 * d.drum_radius_m();
    for (int k = 0; k < 20000; ++k) a.step(5e-5, torque, 300.0, 0.0);
    EXPECT_NEAR(a.tension_n(), 2.0, 0.06);  // within Coulomb friction / drum radius
}

TEST(WireActuator, TorqueIsLimitedAndNaNIsZero) {
    const WireDeviceConfig d = default_device_config("three-wire");
    WireActuator a(d);
    a.reset(300.0, 1.0);
    a.step(5e-5, 100.0, 300.0, 0.0);
    EXPECT_DOUBLE_EQ(a.applied_torque_nm(), d.motor.torque_limit_nm);
    a.step(5e-5, -100.0, 300.0, 0.0);
    EXPECT_DOUBLE_EQ(a.applied_torque_nm(), -d.motor.torque_limit_nm);
    a.step(5e-5, std::numeric_limits<double>::quiet_NaN(), 300.0, 0.0);
    EXPECT_DOUBLE_EQ(a.applied_torque_nm(), 0.0);
}

TEST(WireActuator, EncoderResolutionAndSensorNoise) {
    WireDeviceConfig d = default_device_config("three-wire");
    WireActuator a(d);
    a.reset(300.0, 1.0);
    // Encoder: whole counts; the free length it reports is within half a count of the truth.
    const double count_mm = d.drum_radius_mm * 2.0 * M_PI / d.encoder.counts_per_rev;
    for (int k = 0; k < 2000; ++k) {
        a.step(5e-5, 0.3 * d.drum_radius_m(), 300.0 - k * 0.01, -200.0);
        EXPECT_LE(std::abs(a.encoder_free_length_mm() - a.free_length_mm()), 0.5 * count_mm + 1e-9);
    }
    // Tension sensor: mean and spread of the readings match the model.
    WireActuator b(d);
    b.reset(300.0, 2.0);
    NoiseSource noise(7);
    double sum = 0.0, sum_sq = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const double r = b.read_tension_n(noise);
        sum += r;
        sum_sq += r * r;
        EXPECT_NEAR(std::remainder(r, d.tension_sensor.resolution_n), 0.0, 1e-9);
    }
    const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
    EXPECT_NEAR(mean, 2.0, 0.002);
    EXPECT_NEAR(sd, std::hypot(d.tension_sensor.noise_n, d.tension_sensor.resolution_n / std::sqrt(12.0)), 0.002);
}

TEST(SimulatedWireDevice, DeterministicForASeed) {
    const WireDeviceConfig d = default_device_config("three-wire");
    auto run = [&](std::uint64_t seed) {
        SimulatedWireDevice dev(d, seed);
        dev.reset(Vec3(80, 60, 20), d.tension_min_n);
        DeviceReadings r;
        double acc = 0.0;
        const PerWire torque{0.004, 0.005, 0.006};
        for (int k = 0; k < 200; ++k) {
            dev.write_torques(std::span<const double>(torque.data(), 3));
            for (int s = 0; s < 20; ++s) dev.step(5e-5, Vec3(80, 60, 20 + 0.01 * k), Vec3(0, 0, 10));
            dev.read(r);
            acc += r.tension_n[0] + r.length_mm[1];
        }
        return acc;
    };
    EXPECT_EQ(run(5), run(5));
    EXPECT_NE(run(5), run(6));
}

TEST(SimulatedWireDevice, ReadsLengthsAndDirection) {
    const WireDeviceConfig d = default_device_config("one-wire");
    SimulatedWireDevice dev(d, 1);
    const Vec3 p(60, 40, 10);
    dev.reset(p, d.tension_min_n);
    DeviceReadings r;
    dev.read(r);
    ASSERT_TRUE(r.has_direction);
    const Vec3 truth = (p - d.anchors_mm[0]).normalized();
    // 0.01° noise per axis plus 14-bit quantisation: well under 0.1°.
    EXPECT_LT(std::acos(std::clamp(r.wire1_direction.dot(truth), -1.0, 1.0)) * 180.0 / M_PI, 0.1);
    EXPECT_NEAR(r.length_mm[0], (p - d.anchors_mm[0]).norm(), 0.01);
}

// The one-wire device, whatever the ideal force: the force commanded and the force the cable
// applies both lie on the wire, pulling toward the anchor.
TEST(OneWireDevice, NeverAppliesAForceOffTheWireAxis) {
    const WireDeviceConfig d = default_device_config("one-wire");
    // A steep tilted plane under a moving thimble gives ideal forces in many directions.
    PlaneSurface plane(40.0, -0.6, 0.4);
    HapticController ctl(d);
    ctl.set_surface(&plane);
    SimulatedWireDevice dev(d, 3);
    Vec3 p(70, 50, 26);
    dev.reset(p, d.tension_min_n);
    ctl.reset(p);
    HapticTick tick;
    double worst_commanded = 0.0, worst_physical = 0.0;
    int in_contact = 0;
    for (int k = 0; k < 4000; ++k) {
        ctl.tick(dev, tick);
        // The commanded force is along the wire of the estimated position.
        const Vec3 axis_est = (d.anchors_mm[0] - tick.thimble_mm).normalized();
        const Vec3 f = tick.applied_force_n;
        worst_commanded = std::max(worst_commanded, (f - f.dot(axis_est) * axis_est).norm());
        EXPECT_GE(f.dot(axis_est), 0.0);
        in_contact += tick.contact ? 1 : 0;
        // A wandering thimble (prescribed motion) in and out of the plane.
        for (int s = 0; s < d.physics_substeps(); ++s) {
            const double t = (k * d.physics_substeps() + s + 1) * (d.control_period_s() / d.physics_substeps());
            p = Vec3(70 + 20 * std::sin(2 * t), 50 + 15 * std::sin(3 * t), 18 + 8 * std::cos(4 * t));
            const Vec3 v(40 * std::cos(2 * t), 45 * std::cos(3 * t), -32 * std::sin(4 * t));
            const Vec3 cable = dev.step(d.control_period_s() / d.physics_substeps(), p, v);
            const Vec3 axis = (d.anchors_mm[0] - p).normalized();
            worst_physical = std::max(worst_physical, (cable - cable.dot(axis) * axis).norm());
            EXPECT_GE(cable.dot(axis), 0.0);
        }
    }
    EXPECT_GT(in_contact, 500);
    EXPECT_LT(worst_commanded, 1e-9);
    EXPECT_LT(worst_physical, 1e-9);
}

}  // namespace
}  // namespace videt::haptics
