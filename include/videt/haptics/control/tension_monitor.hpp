#pragma once
// TensionMonitor: the controller's over-tension cut-out, as a real wire device's driver has one.
// Each tick it looks at what the sensors say — every wire's measured tension (N) and the force
// the measured tensions make on the thimble, Σ T_meas · direction (N) — and trips when, for
// `trip_after_s` without a break, a wire pulls harder than tension_max_n + over_tension_margin_n
// or that force changes faster than force_rate_trip_n_per_s. Tripped, the wires are held at
// minimum tension for `hold_s`; then rendering resumes, forces ramping in again from zero. Each
// trip is counted; the tick that holds says so (HapticTick::safety_hold, the trace's
// safety_hold column). The margins stand above what the tension loop and sensor noise make in
// normal contact, so only a fault (a runaway drive, a yanked finger, a broken sensor) trips it.
#include <cstdint>

#include "videt/haptics/common.hpp"

namespace videt::haptics {

struct TensionMonitorParams {
    double over_tension_margin_n = 2.0;       // above tension_max_n
    double force_rate_trip_n_per_s = 2000.0;  // 10× ForceSafety's 200 N/s bound on the commanded force
    double trip_after_s = 0.003;              // the excess must last this long (3 ticks at 1 kHz)
    double hold_s = 0.25;                     // minimum tension for this long after a trip
};

class TensionMonitor {
public:
    TensionMonitor(const TensionMonitorParams& params, int wires, double tension_max_n, double control_period_s);

    void reset();  // armed, no excess seen, the trip count kept
    // One tick's readings. Returns true while the wires must be held (a trip now or still holding).
    bool update(const PerWire& measured_tension_n, const Vec3& measured_force_n);

    bool holding() const { return hold_ticks_left_ > 0; }
    std::int64_t trips() const { return trips_; }
    const TensionMonitorParams& params() const { return params_; }

private:
    TensionMonitorParams params_;
    int wires_;
    double trip_tension_n_;
    double period_s_;
    std::int64_t trip_after_ticks_, hold_ticks_;
    std::int64_t excess_ticks_ = 0, hold_ticks_left_ = 0, trips_ = 0;
    Vec3 last_force_n_ = Vec3::Zero();
    bool have_force_ = false;
};

}  // namespace videt::haptics
