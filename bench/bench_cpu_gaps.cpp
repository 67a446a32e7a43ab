// bench_cpu_gaps: how long this machine takes a CPU away from a real-time thread that never
// sleeps: the floor under the haptic loop's timing figures (issue 6), in the manner of the
// Linux hwlatdetect / cyclictest tools. A thread pinned to one CPU at SCHED_FIFO priority 80
// (as the haptic thread) reads CLOCK_MONOTONIC in a tight loop and records every gap between
// two consecutive readings; a gap is time the CPU ran something else (the kernel, another
// real-time thread, or — on a virtual machine — nothing: the host had descheduled the vCPU).
// It spins for 800 ms of every second and sleeps the rest, below the kernel's real-time
// throttling budget (950 ms per second), which would otherwise stop it for 50 ms.
//
//   bench_cpu_gaps [--seconds S] [--cpu N]      (defaults: 60 s, the last CPU)
// Prints the number of gaps over 20 us, 50 us, 100 us, 200 us, 500 us and 1 ms, and the longest.
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {
double now_s() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}
}  // namespace

int main(int argc, char** argv) {
    double seconds = 60.0;
    int cpu = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) - 1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
        else if (a == "--cpu" && i + 1 < argc) cpu = std::atoi(argv[++i]);
        else {
            std::fprintf(stderr, "bench_cpu_gaps: unknown argument '%s' (use --seconds S, --cpu N)\n", a.c_str());
            return 2;
        }
    }
    if (!(seconds > 0.0) || cpu < 0) {
        std::fprintf(stderr, "bench_cpu_gaps: --seconds must be > 0 and --cpu >= 0\n");
        return 2;
    }
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    const bool pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
    sched_param p{};
    p.sched_priority = 80;
    const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;

    constexpr std::array<double, 6> kLimits{20e-6, 50e-6, 100e-6, 200e-6, 500e-6, 1e-3};
    std::array<long, 6> over{};
    double longest = 0.0, spun = 0.0;
    const double end = now_s() + seconds;
    while (now_s() < end) {
        const double t0 = now_s();
        const double stop = std::min(end, t0 + 0.8);
        double previous = t0;
        for (double t = t0; t < stop; previous = t) {
            t = now_s();
            const double gap = t - previous;
            if (gap > longest) longest = gap;
            for (std::size_t i = 0; i < kLimits.size(); ++i) over[i] += gap > kLimits[i];
        }
        spun += previous - t0;
        const timespec rest{0, 200000000};
        if (now_s() < end) nanosleep(&rest, nullptr);
    }
    std::printf("cpu %d (pinned %s, SCHED_FIFO %s), %.1f s spun: gaps over 20 us %ld, 50 us %ld, 100 us %ld, "
                "200 us %ld, 500 us %ld, 1 ms %ld; longest %.3f ms\n",
                cpu, pinned ? "yes" : "no", fifo ? "yes" : "no", spun, over[0], over[1], over[2], over[3], over[4],
                over[5], longest * 1e3);
    return 0;
}
