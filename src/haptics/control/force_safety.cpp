// Ramp-in, force cap and force-rate bound.
#include "videt/haptics/control/force_safety.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {

ForceSafety::ForceSafety(const SafetyParams& params, double control_period_s)
    : params_(params), period_s_(control_period_s) {}

void ForceSafety::reset() {
    ticks_ = 0;
    last_n_ = Vec3::Zero();
}

double ForceSafety::ramp_gain() const {
    if (!(params_.ramp_time_s > 0.0)) return 1.0;
    const double x = std::clamp(static_cast<double>(ticks_) * period_s_ / params_.ramp_time_s, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);  // smoothstep: no jump in force or its rate at either end
}

bool ForceSafety::filter(const Vec3& ideal_n, bool usable, Vec3& safe_n) {
    ++ticks_;
    if (!usable || !ideal_n.allFinite()) {
        last_n_ = Vec3::Zero();
        safe_n = Vec3::Zero();
        return false;
    }
    Vec3 f = ideal_n;
    const double magnitude = f.norm();
    if (magnitude > params_.max_force_n) f *= params_.max_force_n / magnitude;
    f *= ramp_gain();
    const Vec3 change = f - last_n_;
    const double max_step = params_.max_force_rate_n_per_s * period_s_;
    const double step = change.norm();
    if (step > max_step) f = last_n_ + change * (max_step / step);
    last_n_ = f;
    safe_n = f;
    return true;
}

}  // namespace videt::haptics
