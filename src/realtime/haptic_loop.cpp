// The fixed-rate haptic loop: deadlines, sleep then spin, priority and pinning, statistics.
#include "videt/realtime/haptic_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "core/realtime_thread.hpp"

namespace videt::realtime {
namespace {

double seconds_of(const timespec& ts) { return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec); }

}  // namespace

double MonotonicClock::now_s() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return seconds_of(ts);
}

void MonotonicClock::sleep_until_s(double wall_s) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(std::floor(wall_s));
    ts.tv_nsec = static_cast<long>((wall_s - std::floor(wall_s)) * 1e9);
    if (ts.tv_nsec >= 1000000000L) {
        ts.tv_sec += 1;
        ts.tv_nsec -= 1000000000L;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

double MonotonicClock::thread_cpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return seconds_of(ts);
}

double tick_rate_hz(std::int64_t ticks, double first_start_s, double last_start_s) {
    const double span = last_start_s - first_start_s;
    return span > 0.0 && ticks > 1 ? static_cast<double>(ticks - 1) / span : 0.0;
}

HapticLoop::HapticLoop(const HapticLoopOptions& options, LoopClock& clock)
    : options_(options), clock_(clock), period_dev_ms_(0.001, 100000), tick_ms_(0.001, 100000) {
    options_.spin_s = std::clamp(options_.spin_s, 0.0, 0.9 * options_.period_s);
}

double HapticLoop::rate_hz() const {
    return tick_rate_hz(ticks(), first_start_s_.load(std::memory_order_relaxed),
                        last_start_s_.load(std::memory_order_relaxed));
}

void HapticLoop::enter_realtime(HapticLoopResult& result) const {
    if (options_.cpu >= 0 && pin_to_cpus(options_.cpu, options_.cpu)) result.cpu = options_.cpu;
    if (options_.realtime_priority) result.realtime_priority = request_fifo_priority(80);
}

double HapticLoop::wait_for(double deadline, double before_s, double& max_gap) {
    const double wake = deadline - options_.spin_s;
    clock_.sleep_until_s(wake);
    double reading = clock_.now_s();
    max_gap = std::max(max_gap, reading - std::max(wake, before_s));  // the sleep's overshoot
    while (reading < deadline) {
        const double next = clock_.now_s();
        max_gap = std::max(max_gap, next - reading);
        reading = next;
    }
    return reading;
}

HapticLoopResult HapticLoop::run(const Tick& tick, const std::atomic<bool>& stop) {
    HapticLoopResult r;
    enter_realtime(r);
    const double period = options_.period_s, threshold = options_.overrun_threshold_s;
    double max_gap = 0.0, previous = -1.0;
    double after = clock_.now_s();
    double deadline = after + period;
    while (!stop.load(std::memory_order_relaxed)) {
        const double start = wait_for(deadline, after, max_gap);
        r.max_gap_ms = std::max(r.max_gap_ms, max_gap * 1e3);
        if (start - deadline > threshold) {
            ++(max_gap > threshold ? r.overruns_host : r.overruns_own);
            overruns_.fetch_add(1, std::memory_order_relaxed);
        }
        max_gap = 0.0;
        if (previous >= 0.0)
            period_dev_ms_.add(std::fabs(start - previous - period) * 1e3);
        else
            first_start_s_.store(start, std::memory_order_relaxed);
        previous = start;

        const double cpu_before = clock_.thread_cpu_s();
        const double tick_start = clock_.now_s();
        tick(start);
        const double tick_end = clock_.now_s();
        const double cpu_s = clock_.thread_cpu_s() - cpu_before;
        tick_ms_.add((tick_end - tick_start) * 1e3);
        // The tick's time off the CPU (its CPU time spans the two clock readings around it).
        max_gap = std::max(max_gap, (tick_end - start) - cpu_s);
        last_start_s_.store(start, std::memory_order_relaxed);
        ticks_.fetch_add(1, std::memory_order_relaxed);

        deadline += period;
        after = clock_.now_s();
        max_gap = std::max(max_gap, after - tick_end);
        if (after > deadline + period) {  // far behind: skip the deadlines already past
            const auto skip = static_cast<std::int64_t>(std::floor((after - deadline) / period));
            r.missed_ticks += skip;
            deadline += static_cast<double>(skip) * period;
        }
    }
    r.ticks = ticks();
    r.first_start_s = first_start_s_.load(std::memory_order_relaxed);
    r.last_start_s = last_start_s_.load(std::memory_order_relaxed);
    r.rate_hz = tick_rate_hz(r.ticks, r.first_start_s, r.last_start_s);
    r.period_p99_dev_ms = period_dev_ms_.quantile(0.99);
    r.period_max_dev_ms = period_dev_ms_.max();
    r.overruns_over_threshold = r.overruns_host + r.overruns_own;
    r.tick_ms_p99 = tick_ms_.quantile(0.99);
    r.tick_ms_max = tick_ms_.max();
    return r;
}

}  // namespace videt::realtime
