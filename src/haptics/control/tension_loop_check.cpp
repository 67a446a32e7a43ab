// The tension loop's step response on the simulated actuator, and the check built on it.
#include "videt/haptics/control/tension_loop_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "videt/error.hpp"
#include "videt/haptics/control/tension_controller.hpp"
#include "videt/haptics/device/random.hpp"
#include "videt/haptics/device/wire_actuator.hpp"

namespace videt::haptics {
namespace {

constexpr double kLowS = 0.1, kHighS = 0.4, kBackS = 0.4;  // phases: t_min, t_max, t_min again
constexpr double kWindowS = 0.1;                           // the last part of a phase judged
constexpr double kMaxPeakShare = 1.5, kMaxSwingShare = 0.5;  // of tension_max_n (the header says why)

// Least, greatest and sum of the tensions seen in one judged window.
struct WindowStats {
    double min = 1e300, max = -1e300, sum = 0.0;
    void add(double t) {
        min = std::min(min, t);
        max = std::max(max, t);
        sum += t;
    }
};

}  // namespace

TensionStepResponse tension_step_response(const WireDeviceConfig& d, double wire_length_mm, double ramp_n_per_s) {
    WireActuator wire(d);
    TensionController pid(d);
    NoiseSource noise(1);
    wire.reset(wire_length_mm, d.tension_min_n);
    const int substeps = d.physics_substeps();
    const double dt = d.control_period_s() / substeps;
    const int ticks = static_cast<int>(std::lround((kLowS + kHighS + kBackS) * d.control_rate_hz));
    const int low_from = static_cast<int>(std::lround((kLowS + kHighS) * d.control_rate_hz));
    const int window = static_cast<int>(std::lround(kWindowS * d.control_rate_hz));
    TensionStepResponse r;
    WindowStats high, low;
    PerWire setpoint{}, measured{}, torque{}, used{};
    for (int k = 0; k < ticks; ++k) {
        // The set-point ramps between the limits at ramp_n_per_s (a step would be no haptic
        // controller's command: its force is rate-limited).
        const double time = k * d.control_period_s();
        const double up = std::clamp((time - kLowS) * ramp_n_per_s, 0.0, d.tension_max_n - d.tension_min_n);
        const double down = std::clamp((time - kLowS - kHighS) * ramp_n_per_s, 0.0, d.tension_max_n - d.tension_min_n);
        setpoint.fill(d.tension_min_n + up - down);
        measured.fill(wire.read_tension_n(noise));
        pid.update(setpoint, measured, torque, used);
        for (int s = 0; s < substeps; ++s) wire.step(dt, torque[0], wire_length_mm, 0.0);
        const double t = wire.tension_n();
        if (!std::isfinite(t)) {
            r.peak_n = t;
            return r;
        }
        r.peak_n = std::max(r.peak_n, t);
        if (k >= low_from - window && k < low_from) high.add(t);
        if (k >= ticks - window) low.add(t);
    }
    r.high_swing_n = high.max - high.min;
    r.high_mean_n = high.sum / window;
    r.low_swing_n = low.max - low.min;
    r.low_mean_n = low.sum / window;
    return r;
}

void check_tension_loop(const WireDeviceConfig& d, double ramp_n_per_s, const std::string& source) {
    const auto [shortest, longest] = wire_length_range_mm(d);
    for (const double length : {shortest, longest}) {
        const TensionStepResponse r = tension_step_response(d, length, ramp_n_per_s);
        const bool ok = std::isfinite(r.peak_n) && r.peak_n <= kMaxPeakShare * d.tension_max_n &&
                        r.high_swing_n <= kMaxSwingShare * d.tension_max_n;
        if (ok) continue;
        std::ostringstream s;
        s << source << ": the tension loop is unstable on a " << length << " mm wire: a ramp from tension_min_n "
          << d.tension_min_n << " N to tension_max_n " << d.tension_max_n << " N ";
        if (!std::isfinite(r.peak_n))
            s << "drives the simulated cable to non-finite tension";
        else
            s << "peaks at " << r.peak_n << " N (at most " << kMaxPeakShare * d.tension_max_n << ") and holds "
              << r.high_mean_n << " N swinging by " << r.high_swing_n << " N (at most "
              << kMaxSwingShare * d.tension_max_n << ")";
        s << " (set by motor.rotor_inertia_kg_m2 " << d.motor.rotor_inertia_kg_m2 << ", cable.axial_stiffness_n "
          << d.cable.axial_stiffness_n << ", drum_radius_mm " << d.drum_radius_mm << " and pid.kp " << d.pid.kp
          << ", pid.ki_per_s " << d.pid.ki_per_s << ", pid.kd_s " << d.pid.kd_s << ")";
        throw Error(s.str());
    }
}

}  // namespace videt::haptics
