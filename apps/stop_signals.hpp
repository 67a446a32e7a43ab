#pragma once
// StopSignals: while one lives, SIGINT and SIGTERM set its flag instead of ending the process.
// The command hands the flag to the loop that polls it (PipelineOptions::stop,
// ExploreOptions::stop), which ends early; the command then writes what it has, prints its
// summary and exits kInterruptedExit (130, as a shell reports a process ended by SIGINT).
// One at a time; the previous actions come back when it ends.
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
    struct sigaction previous_int_ {}, previous_term_ {};
};

}  // namespace videt::cli
