#pragma once
// ForceSafety: what stands between the ideal force (N) and the device, every tick.
//  - ramp-in: the force is scaled by a smooth ramp from 0 to 1 over ramp_time_s after reset;
//  - cap: |f| ≤ max_force_n;
//  - rate bound: |f(t) − f(t − T)| ≤ max_force_rate_n_per_s · T, so that a model that changes
//    under the finger (an object brought nearer) makes the force rise smoothly, not kick;
//  - unusable input (non-finite force, no position, empty model): the result is "idle" — the
//    caller sends minimum tension only — and the rate-bounded state restarts from zero.
#include "videt/haptics/common.hpp"

namespace videt::haptics {

struct SafetyParams {
    double ramp_time_s = 0.5;               // forces ramp in over the first half second
    double max_force_n = 8.0;               // Novint Falcon's maximum; above every 1–4 wire need here
    double max_force_rate_n_per_s = 200.0;  // 0.2 N per 1 ms tick: above what contact at 100 mm/s needs
};

class ForceSafety {
public:
    explicit ForceSafety(const SafetyParams& params, double control_period_s);

    void reset();  // the ramp starts again at the next tick

    // One tick. `usable` false (or a non-finite force) returns false: idle, send minimum
    // tension. Otherwise writes the safe force into `safe_n` and returns true.
    bool filter(const Vec3& ideal_n, bool usable, Vec3& safe_n);

    double ramp_gain() const;  // the current ramp factor in [0, 1]
    const SafetyParams& params() const { return params_; }

private:
    SafetyParams params_;
    double period_s_;
    long long ticks_ = 0;
    Vec3 last_n_ = Vec3::Zero();
};

}  // namespace videt::haptics
