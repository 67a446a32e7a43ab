// The serial wire device's host driver against a hostile device on a real pseudo-terminal: a
// fake firmware that, after a good handshake and good states, sends only states the host must
// refuse (a wire count that does not match), says its hardware is not safe (over-current, a flag
// protocol 1 does not define), sends a −5 N tension, falls silent, or answers with a handshake out
// of its physical ranges. It records every command frame the host sends, so that each test can
// check the property that keeps a finger safe: once the link is lost or faulted, every command
// is a disable. And `videt run --device serial:PTY` killed by SIGTERM, SIGINT, SIGHUP or SIGABRT:
// the last frame the device reads is a disable.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "device_handshake.hpp"
#include "scratch_dir.hpp"
#include "stop_signals.hpp"
#include "videt/device_core/protocol.hpp"
#include "videt/error.hpp"
#include "videt/haptics/device/serial_wire_device.hpp"

namespace videt::haptics {
namespace {

namespace dc = device_core;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point origin, Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(t - origin).count();
}

// A reading in counts as the fake device sends it: saturated to an int32's range (a handshake
// out of its physical ranges, 1e-30 N per count, would otherwise overflow the conversion).
std::int32_t to_counts(double value) {
    if (std::isnan(value)) return 0;
    return static_cast<std::int32_t>(std::clamp(value, -2147483648.0, 2147483647.0));
}

// What the fake device does once it has sent `good_states` good states (and, with on_cue, been
// cued).
enum class Then { good, wrong_wire_count, over_current, undefined_flag, silence };

struct Script {
    dc::Handshake handshake = three_wire_handshake(3, 0);
    int good_states = 300;
    Then then = Then::good;
    bool on_cue = false;
    int negative_tension_every = 0;  // a −5 N tension on wire 2 in every N-th state (good ones)
    int noise_tension_every = 0;     // a −0.1 N tension (sensor noise at slack) on wire 1 in every N-th
};

// The fake device: a thread at 1 kHz on the master end of a pseudo-terminal. Answers every hello
// with its handshake, parses every command frame the host sends (logged with when it arrived)
// and, once a hello came, sends a state each period as its script says.
class HostileDevice {
public:
    struct Received {
        Clock::time_point at;
        bool enable = false;
        std::uint16_t sequence = 0;
    };

    explicit HostileDevice(Script script) : script_(script) {
        thread_ = std::thread([this] { run(); });
    }
    ~HostileDevice() {
        stop_ = true;
        thread_.join();
    }
    const std::string& path() const { return pty_.path; }
    Clock::time_point origin() const { return origin_; }
    void cue() { cued_ = true; }
    // Sends no more states; returns once its thread has seen it.
    void quiet() {
        quiet_ = true;
        for (int i = 0; i < 5000 && !quiet_seen_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    int states_sent() const { return states_sent_.load(); }
    int negative_states() const { return negative_states_.load(); }
    bool hostile() const { return hostile_.load(); }
    Clock::time_point hostile_since() const {  // when the first hostile state (or the silence) began
        std::lock_guard<std::mutex> lock(mutex_);
        return hostile_since_;
    }
    std::vector<Received> commands() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return commands_;
    }
    int enabled_commands() const { return enabled_.load(); }
    // Waits (at most 5 s) until it has read `count` commands.
    void wait_for_commands(std::int64_t count) const {
        for (int i = 0; i < 5000 && static_cast<std::int64_t>(commands().size()) < count; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // Waits (at most 2 s) until nothing more arrives for 50 ms: what a host that ended wrote has
    // been read.
    void drain() const {
        std::size_t seen = commands().size();
        for (int quiet_ms = 0, i = 0; quiet_ms < 50 && i < 2000; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            const std::size_t now = commands().size();
            quiet_ms = now == seen ? quiet_ms + 1 : 0;
            seen = now;
        }
    }

private:
    void run() {
        auto next = Clock::now();
        bool session = false;
        int states = 0;
        dc::FrameParser parser;
        std::uint16_t sequence = 0;
        std::uint8_t payload[dc::kMaxPayloadBytes], out[dc::kMaxFrameBytes];
        while (!stop_) {
            next += std::chrono::microseconds(1000);
            std::this_thread::sleep_until(next);
            std::uint8_t in[512];
            for (ssize_t n; (n = ::read(pty_.master, in, sizeof in)) > 0;)
                for (ssize_t i = 0; i < n; ++i) {
                    if (!parser.feed(in[i])) continue;
                    const dc::Frame& f = parser.frame();
                    if (f.type == dc::MessageType::hello) {
                        const std::size_t m = dc::write_frame(dc::MessageType::handshake, sequence++, payload,
                                                              dc::encode(script_.handshake, payload), out, sizeof out);
                        (void)!::write(pty_.master, out, m);
                        session = true;
                    } else if (f.type == dc::MessageType::command) {
                        dc::Command c;
                        if (!dc::decode(f.payload, f.payload_bytes, c)) {
                            ADD_FAILURE() << "the host sent a command frame that is not a command";
                            continue;
                        }
                        std::lock_guard<std::mutex> lock(mutex_);
                        commands_.push_back({Clock::now(), c.enable, f.sequence});
                        if (c.enable) ++enabled_;
                    }
                }
            if (!session) continue;
            if (quiet_) {
                quiet_seen_ = true;
                continue;
            }
            const bool turned = states >= script_.good_states && (!script_.on_cue || cued_) && script_.then != Then::good;
            if (turned && !hostile_) {
                std::lock_guard<std::mutex> lock(mutex_);
                hostile_since_ = Clock::now();
                hostile_ = true;
            }
            if (turned && script_.then == Then::silence) continue;
            dc::State s;
            s.device_time_us = static_cast<std::uint32_t>(ms_since(origin_, Clock::now()) * 1e3);
            s.wires = 3;
            ++states;
            for (int w = 0; w < 3; ++w) {
                s.encoder_counts[w] = to_counts((300.0 + w) * script_.handshake.counts_per_mm);
                s.tension_counts[w] = to_counts(1.5 / script_.handshake.tension_n_per_count);
            }
            if (script_.negative_tension_every > 0 && states % script_.negative_tension_every == 0) {
                s.tension_counts[1] = to_counts(-5.0 / script_.handshake.tension_n_per_count);
                ++negative_states_;
            }
            if (script_.noise_tension_every > 0 && states % script_.noise_tension_every == 1)
                s.tension_counts[0] = to_counts(-0.1 / script_.handshake.tension_n_per_count);
            if (turned && script_.then == Then::wrong_wire_count) s.wires = 4;  // the session has 3
            if (turned && script_.then == Then::over_current) s.status |= dc::kOverCurrent;
            if (turned && script_.then == Then::undefined_flag) s.status |= 1u << 9;
            const std::size_t m = dc::write_frame(dc::MessageType::state, sequence++, payload, dc::encode(s, payload), out,
                                                  sizeof out);
            (void)!::write(pty_.master, out, m);
            states_sent_ = states;
        }
    }

    Script script_;
    PseudoTerminal pty_;  // before the thread that uses it, closed after it is joined
    const Clock::time_point origin_ = Clock::now();
    std::atomic<bool> stop_{false}, cued_{false}, quiet_{false}, quiet_seen_{false}, hostile_{false};
    std::atomic<int> states_sent_{0}, negative_states_{0}, enabled_{0};
    mutable std::mutex mutex_;
    std::vector<Received> commands_;
    Clock::time_point hostile_since_{};
    std::thread thread_;
};

SerialDeviceOptions options_for(const std::string& path, double lost_after_s) {
    SerialDeviceOptions o;
    o.path = path;
    o.handshake_timeout_s = 1.0;
    o.lost_after_s = lost_after_s;
    return o;
}

// The host's side of a period at 1 kHz: read, then write torques (0.05 N·m each: an enabled
// command that drives the motors); `ticks` of them, or until `until()` holds (then returns when).
template <typename Until>
Clock::time_point run_host(SerialWireDevice& device, int ticks, DeviceReadings& last, Until until) {
    auto next = Clock::now();
    const double torques[3] = {0.05, 0.05, 0.05};
    for (int k = 0; k < ticks; ++k) {
        next += std::chrono::microseconds(1000);
        std::this_thread::sleep_until(next);
        device.read(last);
        device.write_torques(torques);
        if (until()) return Clock::now();
    }
    return Clock::time_point{};
}

// What the device received: the commands after the last enabled one (all disables by definition)
// and when the first of them arrived.
struct Ending {
    int enabled_before = 0;           // enabled commands up to the last
    std::size_t disables_after = 0;   // commands after the last enabled one
    Clock::time_point first_disable;  // the first of those
};
Ending ending_of(const std::vector<HostileDevice::Received>& commands) {
    Ending e;
    std::size_t last_enabled = commands.size();
    for (std::size_t i = 0; i < commands.size(); ++i)
        if (commands[i].enable) {
            last_enabled = i;
            ++e.enabled_before;
        }
    const std::size_t first = last_enabled == commands.size() ? 0 : last_enabled + 1;
    e.disables_after = commands.size() - first;
    if (first < commands.size()) e.first_disable = commands[first].at;
    return e;
}

constexpr int kTicksAfter = 200;  // the host's loop goes on writing torques this long after the trouble

// The hostile part begins after good states; the host's loop writes enabled torques until the
// driver says `trouble()`, then kTicksAfter more: every one of them, and whatever the I/O thread
// sent, must reach the device as a disable.
// The lost tests' device timeout: 100 ms, so that a thread held up on a loaded machine does not
// make the device lost before the hostile part begins (at the driver's 10 ms, beside other
// builds on a 2-core machine, 3 runs in 5 were); VIDET_HOSTILE_LOST_AFTER_MS sets another, to
// measure at 10 ms. The driver must say so within 20 timeouts of the hostile part's start (a
// link that never ends does not), after the 300 good states.
const double kLostAfterS =
    std::getenv("VIDET_HOSTILE_LOST_AFTER_MS") ? std::atof(std::getenv("VIDET_HOSTILE_LOST_AFTER_MS")) * 1e-3 : 0.1;
const int kTroubleTicks = 300 + static_cast<int>(20 * std::max(kLostAfterS, 0.05) * 1e3);

template <typename Trouble>
void expect_only_disables_after(HostileDevice& fake, SerialWireDevice& device, Trouble trouble, const char* what) {
    DeviceReadings r;
    const Clock::time_point seen = run_host(device, kTroubleTicks, r, [&] { return fake.hostile() && trouble(); });
    ASSERT_NE(seen, Clock::time_point{}) << "the driver did not say " << what << " in 20 timeouts of hostile states";
    run_host(device, kTicksAfter, r, [] { return false; });
    fake.wait_for_commands(device.statistics().commands_sent);  // every command written so far
    const Ending e = ending_of(fake.commands());
    EXPECT_GT(e.enabled_before, 100) << "the motors were driven before";
    EXPECT_GE(e.disables_after, static_cast<std::size_t>(kTicksAfter))
        << "an enabled command after the driver said " << what << ": every one since must be a disable";
    const Clock::time_point since = fake.hostile_since();
    EXPECT_GE(ms_since(since, e.first_disable), 0.0) << "the disable came because of the hostile states";
    const std::string line = std::string(what) + ": first disable " + std::to_string(ms_since(since, e.first_disable)) +
                             " ms after the first hostile state, the driver said so " +
                             std::to_string(ms_since(since, seen)) + " ms after it";
    std::printf("[ measured ] %s\n", line.c_str());
    ::testing::Test::RecordProperty("measured", line);
}

// (a) After a good start the device sends only states with a wire count that does not match the
// handshake's: none is usable, so none is word from the device — it is lost after its timeout,
// and from then on it gets only disables (no set-point from the old reading).
TEST(HostileDevice, OnlyRefusedStatesMakeItLostAndEveryLaterCommandADisable) {
    Script s;
    s.then = Then::wrong_wire_count;
    HostileDevice fake(s);
    SerialWireDevice device(options_for(fake.path(), kLostAfterS));
    expect_only_disables_after(fake, device, [&] { return device.lost(); }, "lost (refused states)");
    const SerialLinkStatistics st = device.statistics();
    EXPECT_TRUE(st.lost);
    EXPECT_GE(st.silence_ms_when_lost, 1e3 * kLostAfterS) << "from the last usable state";
    EXPECT_GT(st.rejected_readings, 5) << "each refused state counted";
    EXPECT_EQ(st.fault_flags, 0);
}

// (e) The line goes silent (the device still listens): lost, then only disables.
TEST(HostileDevice, SilenceMakesItLostAndEveryLaterCommandADisable) {
    Script s;
    s.then = Then::silence;
    HostileDevice fake(s);
    SerialWireDevice device(options_for(fake.path(), kLostAfterS));
    expect_only_disables_after(fake, device, [&] { return device.lost(); }, "lost (silence)");
    EXPECT_TRUE(device.lost());
    EXPECT_FALSE(device.faulted());
}

// (b) The device flags over-current (its states otherwise good): faulted, named, then only
// disables; the link itself is not lost.
TEST(HostileDevice, OverCurrentFaultsItAndEveryLaterCommandIsADisable) {
    Script s;
    s.then = Then::over_current;
    HostileDevice fake(s);
    SerialWireDevice device(options_for(fake.path(), 0.5));
    expect_only_disables_after(fake, device, [&] { return device.faulted(); }, "faulted (over-current)");
    EXPECT_TRUE(device.faulted());
    EXPECT_EQ(device.fault(), "over-current (status bit 0)");
    EXPECT_EQ(device.statistics().fault_flags, dc::kOverCurrent);
    EXPECT_FALSE(device.lost()) << "its states are still usable";
}

// A status flag protocol 1 does not define: the host cannot judge the device, so it is a fault.
TEST(HostileDevice, AStatusFlagTheProtocolDoesNotDefineFaultsIt) {
    Script s;
    s.then = Then::undefined_flag;
    HostileDevice fake(s);
    SerialWireDevice device(options_for(fake.path(), 0.5));
    expect_only_disables_after(fake, device, [&] { return device.faulted(); }, "faulted (status bit 9)");
    EXPECT_EQ(device.fault(), "status bit 9, which protocol 1 does not define");
}

// (d) A −5 N tension (every 3rd state) is refused and counted exactly, the previous reading kept;
// −0.1 N (sensor noise at slack, every 5th) is a reading.
TEST(HostileDevice, ANegativeTensionBeyondTheSensorsNoiseIsRefused) {
    Script s;
    s.negative_tension_every = 3;
    s.noise_tension_every = 5;
    HostileDevice fake(s);
    SerialWireDevice device(options_for(fake.path(), 0.5));
    DeviceReadings r;
    double lowest_wire2 = 1e9, lowest_wire1 = 1e9;
    auto next = Clock::now();
    for (int k = 0; k < 500; ++k) {
        next += std::chrono::microseconds(1000);
        std::this_thread::sleep_until(next);
        device.read(r);
        if (r.time_s > 0.0) {  // a state has come
            lowest_wire1 = std::min(lowest_wire1, r.tension_n[0]);
            lowest_wire2 = std::min(lowest_wire2, r.tension_n[1]);
        }
        device.write_torques(std::vector<double>{0.02, 0.02, 0.02});
    }
    fake.quiet();
    for (int i = 0; i < 5000 && device.statistics().states < fake.states_sent(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_GT(fake.negative_states(), 100);
    EXPECT_EQ(device.statistics().rejected_readings, fake.negative_states()) << "each −5 N state, no other";
    EXPECT_GT(lowest_wire2, 1.49) << "no −5 N reading reached the controller (1.5 N to a count)";
    EXPECT_NEAR(lowest_wire1, -0.1, 1e-3) << "sensor noise at slack is a reading";
    EXPECT_FALSE(device.lost());
}

// (c) A handshake value outside its physical range is refused with one line naming the field and
// the value.
TEST(HostileDevice, AHandshakeOutOfItsPhysicalRangesIsRefusedNamingTheField) {
    const auto refused = [](auto change, const std::string& part) {
        dc::Handshake h = three_wire_handshake(3, 0);
        change(h);
        Script s;
        s.handshake = h;
        HostileDevice fake(s);
        try {
            SerialWireDevice device(options_for(fake.path(), 0.5));
            ADD_FAILURE() << "accepted a handshake with " << part;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("serial:" + fake.path() + ": impossible handshake (firmware 3.0.0): " + part),
                      std::string::npos)
                << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
        }
    };
    refused([](dc::Handshake& h) { h.anchors_mm[0][0] = 1e30f; }, "anchor 1 x 1e+30 is outside [-2000, 2000] mm");
    refused([](dc::Handshake& h) { h.anchors_mm[2][2] = -2500.0f; }, "anchor 3 z -2500 is outside [-2000, 2000] mm");
    refused([](dc::Handshake& h) { h.counts_per_mm = 1e-30f; },
            "encoder counts per mm 1e-30 is outside [1, 100000] counts/mm");
    refused([](dc::Handshake& h) { h.counts_per_mm = 1e9f; }, "encoder counts per mm 1e+09 is outside");
    refused([](dc::Handshake& h) { h.tension_n_per_count = 1e30f; },
            "tension scale 1e+30 is outside [1e-07, 0.1] N per count");
    refused([](dc::Handshake& h) { h.tension_n_per_count = 1e-12f; }, "tension scale 1e-12 is outside");
    refused([](dc::Handshake& h) { h.torque_max_nm = 1e6f; }, "largest torque 1e+06 is outside [0, 10] N·m");
    refused([](dc::Handshake& h) { h.torque_max_nm = 0.0f; }, "largest torque 0 N·m is not above 0");
    refused([](dc::Handshake& h) { h.drum_radius_mm = 1e5f; }, "drum radius 100000 is outside [1, 50] mm");
    refused([](dc::Handshake& h) { h.tension_max_n = 1e6f; }, "maximum tension 1e+06 is outside [0, 200] N");
    refused([](dc::Handshake& h) { h.tension_sensor_max_n = 5.0f; },
            "tension sensor range 5 is outside [20, 1000] N (from the maximum tension up)");
    refused([](dc::Handshake& h) { h.tension_sensor_max_n = 1e30f; }, "tension sensor range 1e+30 is outside");
    refused([](dc::Handshake& h) { h.tension_n_per_count = 1e-7f; h.tension_sensor_max_n = 900.0f; },
            "tension sensor range 900 N at 1e-07 N per count is more counts than a state carries");
}

// (f) `videt run --device serial:PTY` driving the device, killed by a signal: the last command
// the device reads is a disable — written by the signal's handler (and, for the signals that end
// the run early, by the driver as its last word too).
TEST(HostileDevice, ARunKilledBySignalSendsADisableLast) {
    for (const int sig : {SIGTERM, SIGINT, SIGHUP, SIGABRT}) {
        SCOPED_TRACE(strsignal(sig));
        const ScratchDir dir;
        HostileDevice fake(Script{});
        // 300 ms: the fake device is a thread beside a whole run on a small machine (as in
        // test_serial_wire_device's runs); 1 s in a sanitizer's build.
        test::Child run(dir.path(), {"run", "--source", "synthetic:person", "--device", "serial:" + fake.path(), "--seconds",
                                     "60", "--json", "--no-realtime-priority", "--device-timeout-ms",
                                     VIDET_SANITIZED ? "1000" : "300"});
        ASSERT_TRUE(test::wait_until(run, [&] { return fake.enabled_commands() > 500; }))
            << "the run never drove the device: " << run.err();
        const std::size_t before = fake.commands().size();
        run.signal(sig);
        const int code = run.wait();
        fake.drain();
        const std::vector<HostileDevice::Received> commands = fake.commands();
        ASSERT_GT(commands.size(), before);
        EXPECT_FALSE(commands.back().enable) << "the last command the device read drives its motors";
        // The handler's own disable (its fixed sequence number; the run's own count is far from
        // it), and after it nothing that drives the motors: it waited for a command being written.
        std::size_t handler = commands.size();
        for (std::size_t i = before; i < commands.size() && handler == commands.size(); ++i)
            if (commands[i].sequence == 0xFFFF && !commands[i].enable) handler = i;
        ASSERT_LT(handler, commands.size()) << "no disable from the signal's handler";
        int enabled_after = 0;
        for (std::size_t i = handler; i < commands.size(); ++i) enabled_after += commands[i].enable;
        EXPECT_EQ(enabled_after, 0) << "enabled commands after the handler's disable";
        std::printf("[ measured ] %s: %zu commands after the signal, the handler's disable the %zu-th of them, %zu "
                    "commands after it (all disables), exit %d\n",
                    strsignal(sig), commands.size() - before, handler - before + 1, commands.size() - handler - 1, code);
        if (sig == SIGABRT) {
            EXPECT_EQ(code, 1000 + SIGABRT) << "SIGABRT's default action, after the disable";
        } else {
            EXPECT_EQ(code, 130) << run.err();
            EXPECT_EQ(nlohmann::json::parse(run.out())["end_reason"], "interrupted");
        }
    }
}

// An exception that escapes a thread of the host (std::terminate): the terminate handler of
// `videt` (install_host_failure_disable) writes the disable before the process aborts. In a
// child process of this test (a death test), the device driven first.
TEST(HostileDevice, AnExceptionEscapingAThreadSendsADisableFirst) {
#if defined(__SANITIZE_THREAD__)
    GTEST_SKIP() << "ThreadSanitizer does not start threads in a child forked from a threaded process";
#endif
    HostileDevice fake(Script{});
    EXPECT_EXIT(
        {
            cli::install_host_failure_disable();
            SerialWireDevice device(options_for(fake.path(), 0.5));
            DeviceReadings r;
            run_host(device, 300, r, [] { return false; });
            std::thread([] { throw std::runtime_error("escaped from a thread"); }).join();
        },
        ::testing::KilledBySignal(SIGABRT), "escaped from a thread");
    fake.drain();
    const std::vector<HostileDevice::Received> commands = fake.commands();
    std::size_t handler = commands.size();
    for (std::size_t i = 0; i < commands.size() && handler == commands.size(); ++i)
        if (commands[i].sequence == 0xFFFF && !commands[i].enable) handler = i;
    ASSERT_LT(handler, commands.size()) << "no disable from the terminate handler";
    EXPECT_GT(fake.enabled_commands(), 100) << "the motors were driven before";
    for (std::size_t i = handler; i < commands.size(); ++i) EXPECT_FALSE(commands[i].enable) << "after the handler's disable";
}

// `videt run`: over-current ends the run with device_fault, refused states with device_lost —
// one line on stderr naming the device and what it said, exit 1, the JSON still printed; the
// device's last command a disable.
TEST(HostileDevice, ARunEndsOnAFaultOrOnRefusedStatesWithOneLine) {
    for (const Then then : {Then::over_current, Then::wrong_wire_count}) {
        const bool fault = then == Then::over_current;
        SCOPED_TRACE(fault ? "over-current" : "refused states");
        const ScratchDir dir;
        Script s;
        s.then = then;
        s.on_cue = true;
        HostileDevice fake(s);
        const std::string timeout_ms = VIDET_SANITIZED ? "1000" : "300";
        test::Child run(dir.path(), {"run", "--source", "synthetic:person", "--device", "serial:" + fake.path(), "--seconds",
                                     "60", "--json", "--no-realtime-priority", "--device-timeout-ms", timeout_ms});
        ASSERT_TRUE(test::wait_until(run, [&] { return fake.enabled_commands() > 500; })) << run.err();
        fake.cue();
        EXPECT_EQ(run.wait(), 1) << run.err();
        fake.drain();
        EXPECT_FALSE(fake.commands().back().enable);
        const std::string err = run.err();
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_NE(err.find("serial:" + fake.path() + ": " +
                           (fault ? "device fault: over-current (status bit 0), disabled"
                                  : "lost (no usable state for " + timeout_ms + " ms)")),
                  std::string::npos)
            << err;
        const nlohmann::json m = nlohmann::json::parse(run.out());
        EXPECT_EQ(m["end_reason"], fault ? "device_fault" : "device_lost");
        EXPECT_GT(m["device_rejected_readings"].get<long long>(), fault ? -1 : 10);
    }
}

}  // namespace
}  // namespace videt::haptics
