#pragma once
// SteeringInput: a hand position given from outside the haptic loop — a sighted person's mouse
// over the relief in the live viewer — that the virtual user's hand goes to instead of following
// its path. Any thread may write (writers take turns on a mutex); the haptic loop reads it each
// tick without waiting and without allocating (a LatestValue: the newest command wins).
// Units: mm, relief (device) frame.
#include <mutex>

#include "videt/realtime/latest_value.hpp"

namespace videt::haptics {

struct SteeringCommand {
    bool active = false;  // true: the hand goes to (x_mm, y_mm); false: back to the virtual user's path
    double x_mm = 0.0, y_mm = 0.0;
};

class SteeringInput {
public:
    // Writers (any thread).
    void steer_to(double x_mm, double y_mm) { set({true, x_mm, y_mm}); }
    void release() { set({false, 0.0, 0.0}); }
    // The haptic loop: whether a new command came since the last call, and the newest one.
    bool refresh() { return latest_.refresh(); }
    const SteeringCommand& current() const { return latest_.read_slot(); }

private:
    void set(const SteeringCommand& c) {
        const std::lock_guard lock(writers_);
        latest_.write_slot() = c;
        latest_.publish();
    }
    std::mutex writers_;
    realtime::LatestValue<SteeringCommand> latest_;
};

}  // namespace videt::haptics
