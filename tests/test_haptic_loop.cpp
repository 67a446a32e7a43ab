// The haptic loop on its own, driven by a fake clock: one tick per period at the deadline,
// deadlines skipped after a long stall, and each overrun told as the machine's (a gap in the
// loop's own clock readings, or wall time of a tick not spent on its CPU) or the loop's own (a
// tick whose own work was too long).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "videt/realtime/haptic_loop.hpp"

namespace videt::realtime {
namespace {

// A clock that moves only when the loop reads it (1 µs per reading: the spin's pace), sleeps
// (to the time asked for, plus an injected lateness) or runs a tick (its scripted wall and CPU
// time). A jump is injected into one reading to stand for the CPU taken from a running thread.
class FakeClock final : public LoopClock {
public:
    double now_s() override {
        wall_ += 1e-6;
        cpu_ += 1e-6;
        if (jump_at_reading_ >= 0 && readings_++ == jump_at_reading_) wall_ += jump_s_;
        return wall_;
    }
    void sleep_until_s(double t) override {
        if (t > wall_) wall_ = t;
        wall_ += late_wake_s_;
        late_wake_s_ = 0.0;
    }
    double thread_cpu_s() override { return cpu_; }

    // The tick: `wall_s` of wall time, of which `cpu_s` on this thread's CPU.
    void run_tick(double wall_s, double cpu_s) {
        wall_ += wall_s;
        cpu_ += cpu_s;
    }
    void jump_at_next_readings(int n, double s) {
        jump_at_reading_ = readings_ + n;
        jump_s_ = s;
    }
    void wake_late_once(double s) { late_wake_s_ = s; }

private:
    double wall_ = 100.0, cpu_ = 0.0;
    long long readings_ = 0, jump_at_reading_ = -1;
    double jump_s_ = 0.0, late_wake_s_ = 0.0;
};

HapticLoopOptions options() {
    HapticLoopOptions o;
    o.period_s = 1e-3;
    o.spin_s = 850e-6;
    return o;
}

TEST(HapticLoop, TicksOncePerPeriodAtTheDeadline) {
    FakeClock clock;
    HapticLoop loop(options(), clock);
    std::atomic<bool> stop{false};
    std::vector<double> starts;
    const HapticLoopResult r = loop.run(
        [&](double start) {
            starts.push_back(start);
            clock.run_tick(20e-6, 20e-6);
            if (starts.size() == 500) stop = true;
        },
        stop);
    ASSERT_EQ(r.ticks, 500);
    for (std::size_t k = 1; k < starts.size(); ++k) EXPECT_NEAR(starts[k] - starts[k - 1], 1e-3, 2e-6) << k;
    EXPECT_NEAR(r.rate_hz, 1000.0, 1.0);
    EXPECT_EQ(r.overruns_over_threshold, 0);
    EXPECT_EQ(r.missed_ticks, 0);
    EXPECT_LT(r.period_max_dev_ms, 0.003);
    EXPECT_NEAR(r.tick_ms_max, 0.021, 0.002);
    EXPECT_LT(r.max_gap_ms, 0.01);
    EXPECT_FALSE(r.realtime_priority);
    EXPECT_EQ(r.cpu, -1);
}

// At 1 kHz (period = the 1 ms threshold) a tick that starts more than 1 ms late can only be the
// machine's: the CPU taken from the loop in its spin (a 3.5 ms gap between two readings, after
// tick 100) or a wake-up 3.5 ms late (after tick 399). A long tick, whether its own work (300)
// or preempted (200), puts the loop more than a period behind: the deadlines already past are
// skipped, and the next tick starts less than a period late.
TEST(HapticLoop, AtOneKilohertzTheOverrunsAreTheMachines) {
    FakeClock clock;
    HapticLoop loop(options(), clock);
    std::atomic<bool> stop{false};
    int k = 0;
    const HapticLoopResult r = loop.run(
        [&](double) {
            ++k;
            if (k == 100) clock.jump_at_next_readings(20, 3.5e-3);  // inside the next spin
            if (k == 200) clock.run_tick(3.5e-3, 0.1e-3);           // preempted while ticking
            else if (k == 300) clock.run_tick(3.5e-3, 3.5e-3);      // its own long work
            else clock.run_tick(20e-6, 20e-6);
            if (k == 399) clock.wake_late_once(3.5e-3);
            if (k == 500) stop = true;
        },
        stop);
    EXPECT_EQ(r.overruns_host, 2);
    EXPECT_EQ(r.overruns_own, 0);
    EXPECT_EQ(r.overruns_over_threshold, 2);
    EXPECT_NEAR(r.max_gap_ms, 3.5, 0.1);
    // Skipped: one deadline after each 2.65 ms late start, two after each 3.5 ms tick.
    EXPECT_EQ(r.missed_ticks, 1 + 2 + 2 + 1);
    EXPECT_EQ(r.ticks, 500);
}

// With a 2 ms period (a 500 Hz device) a 3.5 ms tick leaves the next one 1.5 ms late: the loop's
// own overrun when the tick ran on its CPU all along (tick 50), the machine's when 3.4 ms of it
// was spent off the CPU (tick 100), and the machine's again for a gap in the spin (after 150).
TEST(HapticLoop, ALongTickIsItsOwnOverrunUnlessTheCpuWasTakenAway) {
    FakeClock clock;
    HapticLoopOptions o = options();
    o.period_s = 2e-3;
    HapticLoop loop(o, clock);
    std::atomic<bool> stop{false};
    int k = 0;
    const HapticLoopResult r = loop.run(
        [&](double) {
            ++k;
            if (k == 50) clock.run_tick(3.5e-3, 3.5e-3);
            else if (k == 100) clock.run_tick(3.5e-3, 0.1e-3);
            else clock.run_tick(20e-6, 20e-6);
            if (k == 150) clock.jump_at_next_readings(20, 2.5e-3);
            if (k == 200) stop = true;
        },
        stop);
    EXPECT_EQ(r.overruns_own, 1);
    EXPECT_EQ(r.overruns_host, 2);
    EXPECT_EQ(r.missed_ticks, 0);
    EXPECT_EQ(r.ticks, 200);
}

TEST(HapticLoop, SpinIsClampedToTheThrottlingBudget) {
    FakeClock clock;
    HapticLoopOptions o = options();
    o.spin_s = 5.0;  // more than the period: clamped to 0.9 period
    HapticLoop loop(o, clock);
    std::atomic<bool> stop{false};
    int k = 0;
    const HapticLoopResult r = loop.run(
        [&](double) {
            clock.run_tick(20e-6, 20e-6);
            if (++k == 20) stop = true;
        },
        stop);
    EXPECT_EQ(r.ticks, 20);
    EXPECT_EQ(r.overruns_over_threshold, 0);
}

TEST(HapticLoop, RateOfTheTickSpan) {
    EXPECT_DOUBLE_EQ(tick_rate_hz(1001, 10.0, 11.0), 1000.0);
    EXPECT_EQ(tick_rate_hz(1, 10.0, 10.0), 0.0);
    EXPECT_EQ(tick_rate_hz(0, 0.0, 0.0), 0.0);
}

}  // namespace
}  // namespace videt::realtime
