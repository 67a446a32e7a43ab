#pragma once
// The calling thread's real-time placement: SCHED_FIFO at a priority, and the CPUs it may run on
// — what the haptic loop, the serial driver's I/O thread and the device emulator each ask for.
// Each returns false when the system refuses (no right to it): the thread then runs as it was.
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

namespace videt {

inline bool request_fifo_priority(int priority) {
    sched_param p{};
    p.sched_priority = priority;
    return pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
}

// CPUs first..last (inclusive) only.
inline bool pin_to_cpus(int first, int last) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c = first; c <= last; ++c) CPU_SET(c, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// The live pipeline gives its haptic thread the last CPU: the calling thread keeps to it
// (on_last) or off it. Nothing on a single CPU.
inline bool place_by_last_cpu(bool on_last) {
    const int cpus = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
    if (cpus < 2) return false;
    return on_last ? pin_to_cpus(cpus - 1, cpus - 1) : pin_to_cpus(0, cpus - 2);
}

}  // namespace videt
