// The over-tension cut-out: sustained excess tension or force rate trips a minimum-tension hold.
#include "videt/haptics/control/tension_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {

TensionMonitor::TensionMonitor(const TensionMonitorParams& params, int wires, double tension_max_n,
                               double control_period_s)
    : params_(params),
      wires_(wires),
      trip_tension_n_(tension_max_n + params.over_tension_margin_n),
      period_s_(control_period_s),
      trip_after_ticks_(std::max<std::int64_t>(1, std::llround(params.trip_after_s / control_period_s))),
      hold_ticks_(std::max<std::int64_t>(1, std::llround(params.hold_s / control_period_s))) {}

void TensionMonitor::reset() {
    excess_ticks_ = 0;
    hold_ticks_left_ = 0;
    have_force_ = false;
    last_force_n_ = Vec3::Zero();
}

bool TensionMonitor::update(const PerWire& measured_tension_n, const Vec3& measured_force_n) {
    bool excess = false;
    for (int w = 0; w < wires_; ++w)
        excess |= !(measured_tension_n[w] <= trip_tension_n_);  // NaN counts as an excess
    if (measured_force_n.allFinite()) {
        if (have_force_ && (measured_force_n - last_force_n_).norm() > params_.force_rate_trip_n_per_s * period_s_)
            excess = true;
        last_force_n_ = measured_force_n;
        have_force_ = true;
    } else {
        excess = true;
        have_force_ = false;
    }
    excess_ticks_ = excess ? excess_ticks_ + 1 : 0;
    if (hold_ticks_left_ > 0) {
        --hold_ticks_left_;
        return true;
    }
    if (excess_ticks_ >= trip_after_ticks_) {
        ++trips_;
        excess_ticks_ = 0;
        hold_ticks_left_ = hold_ticks_ - 1;
        return true;
    }
    return false;
}

}  // namespace videt::haptics
