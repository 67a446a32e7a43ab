#pragma once
// HapticLoop: the fixed-rate loop that runs the haptic tick (1 kHz by default) on its own
// thread — absolute deadlines, sleep then spin, real-time priority and CPU pinning, deadline
// skipping after a long overrun, and the statistics of its periods. It knows nothing of
// haptics: each period it calls a tick function with the period's start time. Times in s
// unless a name says ms.
//
// Each period: sleep (clock_nanosleep, TIMER_ABSTIME) until spin_s before the deadline, spin on
// the clock to the deadline, tick, move the deadline one period on; when the loop is more than
// a period behind after a tick, the deadlines already past are skipped (counted as missed).
// A tick that starts more than overrun_threshold_s after its deadline is an overrun, and the
// loop tells whose it is from its own clock readings since the previous tick started:
//  - the machine's (host) when two consecutive readings lie more than the threshold apart —
//    the CPU was taken from a running thread (what bench_cpu_gaps measures) — counting, for the
//    sleep, only its overshoot past the wake-up time asked for and, for the tick itself, only
//    its wall time not spent on this thread's CPU (CLOCK_THREAD_CPUTIME_ID);
//  - its own otherwise: the tick's own work was longer than the period allows.
#include <atomic>
#include <cstdint>
#include <functional>

#include "videt/realtime/histogram.hpp"

namespace videt::realtime {

// The loop's view of time, injectable so that tests can drive it (a fake clock).
class LoopClock {
public:
    virtual ~LoopClock() = default;
    virtual double now_s() = 0;                      // monotonic wall clock
    virtual void sleep_until_s(double wall_s) = 0;   // returns at or after wall_s
    virtual double thread_cpu_s() = 0;               // CPU time this thread has run
};

// CLOCK_MONOTONIC, clock_nanosleep (TIMER_ABSTIME) and CLOCK_THREAD_CPUTIME_ID.
class MonotonicClock final : public LoopClock {
public:
    double now_s() override;
    void sleep_until_s(double wall_s) override;
    double thread_cpu_s() override;
};

struct HapticLoopOptions {
    double period_s = 1e-3;
    // Sleep until this long before each deadline, then spin to it; clamped to [0, 0.9 period] so
    // that a SCHED_FIFO thread stays under the kernel's real-time throttling budget (950 ms per
    // second). Waking from a sleep is what is late on a busy or virtual machine.
    double spin_s = 850e-6;
    double overrun_threshold_s = 1e-3;
    bool realtime_priority = false;  // ask for SCHED_FIFO (priority 80) for the calling thread
    int cpu = -1;                    // pin the calling thread to this CPU (−1: leave it)
};

struct HapticLoopResult {
    std::int64_t ticks = 0;
    double first_start_s = 0.0, last_start_s = 0.0;  // clock times of the first and last tick
    double rate_hz = 0.0;                            // (ticks − 1) / (last − first start)
    double period_p99_dev_ms = 0.0;                  // 99th percentile of |period − nominal|
    double period_max_dev_ms = 0.0;
    std::int64_t overruns_over_threshold = 0;        // overruns_host + overruns_own
    std::int64_t overruns_host = 0;                  // the machine took the CPU away (see above)
    std::int64_t overruns_own = 0;                   // the loop's own work was too long
    std::int64_t missed_ticks = 0;                   // deadlines skipped
    double tick_ms_p99 = 0.0, tick_ms_max = 0.0;     // wall time of the tick function
    double max_gap_ms = 0.0;                         // longest gap in the loop's readings (see above)
    bool realtime_priority = false;                  // SCHED_FIFO granted
    int cpu = -1;                                    // pinned to this CPU (−1: not pinned)
};

// Rate over the span of tick start times: (ticks − 1) / (last − first); 0 with fewer than 2.
double tick_rate_hz(std::int64_t ticks, double first_start_s, double last_start_s);

class HapticLoop {
public:
    // Called once per period with the period's start time (clock time, s).
    using Tick = std::function<void(double start_s)>;

    HapticLoop(const HapticLoopOptions& options, LoopClock& clock);

    // Runs on the calling thread until `stop` is set (checked once per period), then returns
    // its statistics. Nothing in the loop allocates.
    HapticLoopResult run(const Tick& tick, const std::atomic<bool>& stop);

    // Live counters, readable from any thread while run() goes on.
    std::int64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
    std::int64_t overruns() const { return overruns_.load(std::memory_order_relaxed); }
    double rate_hz() const;

private:
    void enter_realtime(HapticLoopResult& result) const;
    // Sleep then spin to `deadline`; returns the start time and raises max_gap with the gaps seen.
    double wait_for(double deadline, double before_s, double& max_gap);

    HapticLoopOptions options_;
    LoopClock& clock_;
    FixedHistogram period_dev_ms_;
    FixedHistogram tick_ms_;
    std::atomic<std::int64_t> ticks_{0}, overruns_{0};
    std::atomic<double> first_start_s_{0.0}, last_start_s_{0.0};
};

}  // namespace videt::realtime
