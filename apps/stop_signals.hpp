#pragma once
// StopSignals: while one lives, SIGINT, SIGTERM and SIGHUP set its flag instead of ending the
// process, and write a disable to every real wire device open (disable_open_serial_devices:
// every later command of theirs is a disable). The command hands the flag to the loop that polls
// it (PipelineAttachments::stop, ExploreOptions::stop), which ends early; the command then writes
// what it has, prints its summary and exits kInterruptedExit (130, as a shell reports a process
// ended by SIGINT). One at a time; the previous actions come back when it ends.
//
// install_host_failure_disable(): for the whole process, SIGABRT and std::terminate (an
// exception that escaped any thread) write that disable too, then end the process as they would
// have (SIGABRT's default action, the previous terminate handler). SIGKILL cannot be caught: the
// device's own watchdog (20 ms) holds it then.
#include <atomic>
#include <csignal>

namespace videt::cli {

inline constexpr int kInterruptedExit = 130;

class StopSignals {
public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    const std::atomic<bool>* flag() const;
    bool stopped() const { return flag()->load(); }

private:
    struct sigaction previous_int_ {}, previous_term_ {}, previous_hup_ {};
};

void install_host_failure_disable();

}  // namespace videt::cli
