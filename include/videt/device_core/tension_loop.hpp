#pragma once
// TensionLoop: the per-wire tension PID that turns tension set-points (N) and the measured
// tensions (N) into motor torques (N·m), once per control period — one algorithm for the host
// (haptics::TensionController, in double) and for a device that closes its tension loop itself
// (DeviceCore, in float), freestanding like the rest of device_core/. Per wire, in tension units:
//     T_ref = prefilter(T_set)  (critically damped, second order: two first-order stages),
//     u = T_ref (feed-forward) + kp·e + I − kd·d(T_meas)/dt,   e = T_ref − T_meas,
//     I ← clamp(I + ki·e·T, ±integral_limit)   (held while the torque saturates the same way),
//     torque = clamp(r · u, ±torque_limit),
// the derivative taken on the measurement (no kick on set-point steps) through a first-order
// filter. Set-points are clamped to [t_min, t_max] first, whatever is asked; a non-finite
// set-point counts as t_min, a non-finite measurement drops that wire to feed-forward only and
// resets its PID.
#include <stddef.h>
#include <stdint.h>

namespace videt::device_core {

template <typename Real>
struct TensionLoopParams {
    int wires = 0;
    Real tension_min_n = 0, tension_max_n = 0;
    Real drum_radius_m = 0, torque_limit_nm = 0, period_s = 0;
    Real kp = 0, ki_per_s = 0, kd_s = 0, integral_limit_n = 0;
    bool feedforward = true;
    // Per-period coefficients of the first-order stages, 1 − exp(−2π·f·T): of the derivative
    // filter (f = its cut-off) and of each prefilter stage (f = the set-point filter's frequency).
    Real derivative_alpha = 1, prefilter_a = 1;
};

// The same parameters in another precision (the host's double as a firmware's float).
template <typename To, typename From>
TensionLoopParams<To> convert(const TensionLoopParams<From>& p) {
    TensionLoopParams<To> q;
    q.wires = p.wires;
    q.tension_min_n = static_cast<To>(p.tension_min_n);
    q.tension_max_n = static_cast<To>(p.tension_max_n);
    q.drum_radius_m = static_cast<To>(p.drum_radius_m);
    q.torque_limit_nm = static_cast<To>(p.torque_limit_nm);
    q.period_s = static_cast<To>(p.period_s);
    q.kp = static_cast<To>(p.kp);
    q.ki_per_s = static_cast<To>(p.ki_per_s);
    q.kd_s = static_cast<To>(p.kd_s);
    q.integral_limit_n = static_cast<To>(p.integral_limit_n);
    q.feedforward = p.feedforward;
    q.derivative_alpha = static_cast<To>(p.derivative_alpha);
    q.prefilter_a = static_cast<To>(p.prefilter_a);
    return q;
}

// MaxWires: the length of the per-wire arrays (the device core's protocol carries 4 wires, the
// host's devices up to haptics::kMaxWires).
template <typename Real, int MaxWires>
class TensionLoop {
public:
    // p.wires must be in [0, MaxWires].
    explicit TensionLoop(const TensionLoopParams<Real>& p) : p_(p) {
        if (p_.wires > MaxWires) p_.wires = MaxWires;
        if (p_.wires < 0) p_.wires = 0;
        reset();
    }

    // Clears integrators and filters; the next measurement starts the derivative and the prefilter.
    void reset() {
        for (int k = 0; k < MaxWires; ++k) {
            integral_n_[k] = previous_measured_n_[k] = filtered_rate_n_s_[k] = 0;
            primed_[k] = prefilter_primed_[k] = false;
        }
    }

    // One period: setpoint_n and measured_n per wire in, torque_nm and the set-points used (after
    // clamping) out; MaxWires entries each, those past the wire count set to 0.
    void update(const Real* setpoint_n, const Real* measured_n, Real* torque_nm, Real* used_setpoint_n) {
        for (int k = 0; k < p_.wires; ++k) {
            const Real sp = finite(setpoint_n[k]) ? clamp(setpoint_n[k], p_.tension_min_n, p_.tension_max_n) : p_.tension_min_n;
            used_setpoint_n[k] = sp;
            const Real meas = measured_n[k];
            if (!prefilter_primed_[k]) {  // the prefilter starts where the wire is (or at the set-point)
                prefilter_primed_[k] = true;
                stage1_n_[k] = stage2_n_[k] = finite(meas) ? clamp(meas, p_.tension_min_n, p_.tension_max_n) : sp;
            }
            stage1_n_[k] += p_.prefilter_a * (sp - stage1_n_[k]);
            stage2_n_[k] += p_.prefilter_a * (stage1_n_[k] - stage2_n_[k]);
            const Real ref = stage2_n_[k];
            const Real ff = p_.feedforward ? ref : Real(0);
            if (!finite(meas)) {
                integral_n_[k] = 0;
                filtered_rate_n_s_[k] = 0;
                primed_[k] = false;
                torque_nm[k] = clamp(p_.drum_radius_m * ff, -p_.torque_limit_nm, p_.torque_limit_nm);
                continue;
            }
            if (!primed_[k]) {
                previous_measured_n_[k] = meas;
                filtered_rate_n_s_[k] = 0;
                primed_[k] = true;
            }
            const Real rate = (meas - previous_measured_n_[k]) / p_.period_s;
            previous_measured_n_[k] = meas;
            filtered_rate_n_s_[k] += p_.derivative_alpha * (rate - filtered_rate_n_s_[k]);
            const Real error = ref - meas;
            const Real pd = ff + p_.kp * error - p_.kd_s * filtered_rate_n_s_[k];
            // Conditional integration: do not wind further into a saturated output.
            const Real candidate =
                clamp(integral_n_[k] + p_.ki_per_s * error * p_.period_s, -p_.integral_limit_n, p_.integral_limit_n);
            const Real raw_torque = p_.drum_radius_m * (pd + candidate);
            const bool saturated_high = raw_torque > p_.torque_limit_nm && error > 0;
            const bool saturated_low = raw_torque < -p_.torque_limit_nm && error < 0;
            if (!saturated_high && !saturated_low) integral_n_[k] = candidate;
            torque_nm[k] = clamp(p_.drum_radius_m * (pd + integral_n_[k]), -p_.torque_limit_nm, p_.torque_limit_nm);
        }
        for (int k = p_.wires; k < MaxWires; ++k) torque_nm[k] = used_setpoint_n[k] = 0;
    }

    const TensionLoopParams<Real>& params() const { return p_; }

private:
    static constexpr bool finite(Real x) { return x == x && x - x == Real(0); }
    static constexpr Real clamp(Real x, Real lo, Real hi) { return x < lo ? lo : hi < x ? hi : x; }

    TensionLoopParams<Real> p_;
    Real stage1_n_[MaxWires] = {}, stage2_n_[MaxWires] = {};
    Real integral_n_[MaxWires] = {}, previous_measured_n_[MaxWires] = {};
    Real filtered_rate_n_s_[MaxWires] = {};
    bool primed_[MaxWires] = {}, prefilter_primed_[MaxWires] = {};
};

}  // namespace videt::device_core
