// The tension PID: tracks a set-point step on the simulated actuator to within 5% of the step
// (the usual settling band) within 20 ms, without sustained oscillation; never commands a torque or uses a set-point outside the
// device limits, whatever the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "videt/haptics/device/simulated_wire_device.hpp"
#include "videt/haptics/control/tension_controller.hpp"

namespace videt::haptics {
namespace {

struct StepResult {
    double settle_s = -1.0;   // time after the step from which the tension stays within ±5% of the step
    double overshoot_n = 0.0;
    double late_peak_to_peak_n = 0.0;  // true tension, 150–300 ms after the step
};

StepResult step_response(const WireDeviceConfig& d, double from_n, double to_n) {
    SimulatedWireDevice dev(d, 2);
    TensionController pid(d);
    const Vec3 thimble = d.home_mm;  // held still
    dev.reset(thimble, from_n);
    DeviceReadings r;
    PerWire sp{}, torque{}, used{};
    const int n = d.wire_count, sub = d.physics_substeps();
    const double dt = d.control_period_s() / sub;
    StepResult out;
    double lo = 1e9, hi = -1e9, last_outside = 0.0;
    for (int tick = 0; tick < 350; ++tick) {
        dev.read(r);
        for (int k = 0; k < n; ++k) sp[k] = tick >= 50 ? to_n : from_n;
        pid.update(sp, r.tension_n, torque, used);
        dev.write_torques(std::span<const double>(torque.data(), n));
        for (int s = 0; s < sub; ++s) dev.step(dt, thimble, Vec3::Zero());
        if (tick < 50) continue;
        const double t_after = (tick - 49) * d.control_period_s();
        for (int k = 0; k < n; ++k) {
            const double t = dev.true_tension_n(k);
            if (std::abs(t - to_n) > 0.05 * std::abs(to_n - from_n)) last_outside = t_after;
            out.overshoot_n = std::max(out.overshoot_n, to_n > from_n ? t - to_n : to_n - t);
            if (t_after >= 0.15) lo = std::min(lo, t), hi = std::max(hi, t);
        }
    }
    out.settle_s = last_outside;
    out.late_peak_to_peak_n = hi - lo;
    return out;
}

TEST(TensionController, TracksAStepWithin5PercentIn20ms) {
    for (const char* name : {"one-wire", "three-wire", "four-wire"}) {
        const WireDeviceConfig d = default_device_config(name);
        for (auto [from, to] : {std::pair{1.0, 5.0}, std::pair{5.0, 1.0}, std::pair{0.5, 10.0}}) {
            const StepResult s = step_response(d, from, to);
            SCOPED_TRACE(std::string(name) + " step " + std::to_string(from) + " -> " + std::to_string(to) + " N");
            EXPECT_LE(s.settle_s, 0.020) << "settles within 5% after " << s.settle_s * 1e3 << " ms";
            EXPECT_LT(s.overshoot_n, 0.15 * std::abs(to - from));
            // No sustained oscillation: what is left late is sensor-noise-sized.
            EXPECT_LT(s.late_peak_to_peak_n, 0.1 * to);
        }
    }
}

TEST(TensionController, OutputsStayWithinLimitsWhateverTheInput) {
    const WireDeviceConfig d = default_device_config("four-wire");
    TensionController pid(d);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const double inputs[] = {nan, inf, -inf, -5.0, 0.0, 0.3, 1e6, 19.9, 20.1, 3.0};
    PerWire sp{}, meas{}, torque{}, used{};
    for (double a : inputs) {
        for (double b : inputs) {
            for (int k = 0; k < 4; ++k) {
                sp[k] = a;
                meas[k] = b;
            }
            for (int repeat = 0; repeat < 50; ++repeat) {
                pid.update(sp, meas, torque, used);
                for (int k = 0; k < 4; ++k) {
                    ASSERT_TRUE(std::isfinite(torque[k]));
                    ASSERT_LE(std::abs(torque[k]), d.motor.torque_limit_nm);
                    ASSERT_GE(used[k], d.tension_min_n);
                    ASSERT_LE(used[k], d.tension_max_n);
                }
            }
        }
    }
}

}  // namespace
}  // namespace videt::haptics
