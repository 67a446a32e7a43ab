// The stop signals and the host-failure disable (stop_signals.hpp).
#include "stop_signals.hpp"

#include <exception>

#include "videt/haptics/device/serial_wire_device.hpp"

namespace videt::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) {
    g_stop.store(true);
    haptics::disable_open_serial_devices();
}

// SIGABRT: the disable, then the default action (SA_RESETHAND, SA_NODEFER: raised again at once).
extern "C" void on_abort_signal(int) {
    haptics::disable_open_serial_devices();
    ::raise(SIGABRT);
}

std::terminate_handler g_previous_terminate = nullptr;
void on_terminate() {
    haptics::disable_open_serial_devices();
    if (g_previous_terminate) g_previous_terminate();
    std::abort();
}

}  // namespace

StopSignals::StopSignals() {
    g_stop.store(false);
    struct sigaction stop {};
    stop.sa_handler = on_stop_signal;
    sigemptyset(&stop.sa_mask);
    ::sigaction(SIGINT, &stop, &previous_int_);
    ::sigaction(SIGTERM, &stop, &previous_term_);
    ::sigaction(SIGHUP, &stop, &previous_hup_);
}

StopSignals::~StopSignals() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
    ::sigaction(SIGHUP, &previous_hup_, nullptr);
}

const std::atomic<bool>* StopSignals::flag() const { return &g_stop; }

void install_host_failure_disable() {
    struct sigaction abort_action {};
    abort_action.sa_handler = on_abort_signal;
    abort_action.sa_flags = SA_RESETHAND | SA_NODEFER;
    sigemptyset(&abort_action.sa_mask);
    ::sigaction(SIGABRT, &abort_action, nullptr);
    g_previous_terminate = std::set_terminate(on_terminate);
}

}  // namespace videt::cli
