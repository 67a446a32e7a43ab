// The virtual user's finger and arm.
#include "videt/haptics/virtual_user.hpp"

#include <algorithm>
#include <cmath>

namespace videt::haptics {

VirtualUser::VirtualUser(const VirtualUserParams& params, const ExplorationPath& path) : params_(params), path_(path) {
    reset(0.0);
}

void VirtualUser::reset(double start_z_mm, const Vec3& initial_device_force_n) {
    const Vec2 p = path_.at(0.0);
    position_ = Vec3(p.x(), p.y(), start_z_mm);
    velocity_ = Vec3::Zero();
    hand_ = position_;
    hand_force_ = Vec3::Zero();
    idle_sum_n_ = Vec3::Zero();
    idle_samples_ = 0;
    carried_n_ = initial_device_force_n.allFinite() ? Vec3(0.0, 0.0, -initial_device_force_n.z()) : Vec3::Zero();
    time_s_ = 0.0;
    travelled_mm_ = 0.0;
    push_wanted_ = 0.0;
}

void VirtualUser::step(double dt_s, const Vec3& device_force_n) {
    const VirtualUserParams& q = params_;
    const bool hold = time_s_ < q.hold_s;
    // Hand point: still while holding, then along the path at the steady speed.
    const Vec2 hand_xy = path_.at(travelled_mm_);
    Vec2 hand_v = Vec2::Zero();
    if (!hold) {
        // The hand slows down when the finger lags (the arm feels resistance along the way),
        // stopping at stall; sideways loads do not hold it back.
        const Vec2 dir = path_.direction(travelled_mm_);
        const double resistance = q.lateral_stiffness_n_per_mm * dir.dot(hand_xy - Vec2(position_.x(), position_.y()));
        const double go = std::clamp((q.stall_load_n - resistance) / (q.stall_load_n - q.lift_threshold_n), 0.0, 1.0);
        hand_v = q.speed_mm_s * go * dir;
        travelled_mm_ += q.speed_mm_s * go * dt_s;
    }
    // Arm: spring-damper from the hand to the finger, plus the learned idle pull it carries.
    Vec3 spring;
    spring.x() = q.lateral_stiffness_n_per_mm * (hand_xy.x() - position_.x()) +
                 q.lateral_damping_n_s_per_mm * (hand_v.x() - velocity_.x());
    spring.y() = q.lateral_stiffness_n_per_mm * (hand_xy.y() - position_.y()) +
                 q.lateral_damping_n_s_per_mm * (hand_v.y() - velocity_.y());
    spring.z() = q.vertical_stiffness_n_per_mm * (hand_.z() - position_.z()) -
                 q.vertical_damping_n_s_per_mm * velocity_.z();
    if (hold) {
        // Learn the idle pull over the second half of the hold (the device has settled).
        if (time_s_ >= 0.5 * q.hold_s) {
            idle_sum_n_ += device_force_n;
            ++idle_samples_;
        }
        push_wanted_ = 0.0;
    } else {
        if (idle_samples_ > 0) {
            // Only its vertical part, like the finger's weight: the wires' sideways pull changes
            // over the workspace and vanishes in contact (the device then renders the contact
            // force exactly), so carrying a sideways pull learned at the start would bias the
            // resistance the arm feels along its way by as much, by direction of travel.
            carried_n_ = Vec3(0.0, 0.0, -idle_sum_n_.z() / static_cast<double>(idle_samples_));
            idle_samples_ = 0;
        }
        // Vertical force regulation: the push (downward spring load) tracks the wanted push,
        // which gives way to a lift when the finger meets resistance along its way.
        const Vec2 dir = path_.direction(travelled_mm_);
        const double resistance = dir.x() * spring.x() + dir.y() * spring.y();
        push_wanted_ = q.push_n - q.lift_gain * std::max(0.0, resistance - q.lift_threshold_n);
        const double push = -spring.z();
        // It rises faster than regulation_speed_mm_s only as far as the finger itself is pushed
        // up harder than push_n (a model rising under it), not to lift over resistance.
        const double pushed_up = q.regulation_speed_mm_s * (push - q.push_n) / q.push_n;
        const double rise_limit = std::max(q.regulation_speed_mm_s, std::min(q.max_rise_speed_mm_s, pushed_up));
        const double rate = std::clamp(q.regulation_speed_mm_s * (push - push_wanted_) / q.push_n,
                                       -q.lowering_speed_mm_s, rise_limit);
        hand_.z() += rate * dt_s;  // too much push: raise the hand; too little: lower it
    }
    hand_.x() = hand_xy.x();
    hand_.y() = hand_xy.y();
    hand_force_ = spring + carried_n_;
    // Finger: m a = hand + device; a in mm/s² = 1000 · F / m.
    const Vec3 accel = (hand_force_ + device_force_n) * (1000.0 / q.finger_mass_kg);
    velocity_ += accel * dt_s;
    position_ += velocity_ * dt_s;
    time_s_ += dt_s;
}

}  // namespace videt::haptics
