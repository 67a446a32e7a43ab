// The device emulator (device_emulator.hpp): a pseudo-terminal, the device core, the simulated
// device with the virtual user's finger, in real time.
#include "videt/haptics/emulator/device_emulator.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>

#include "core/realtime_thread.hpp"
#include "videt/error.hpp"
#include "videt/haptics/control/tension_controller.hpp"
#include "videt/haptics/session/simulated_plant.hpp"

namespace videt::haptics {
namespace dc = device_core;

namespace {

double monotonic_s() {
    timespec t{};
    ::clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sleep_until_s(double t_s) {
    timespec t{};
    t.tv_sec = static_cast<time_t>(t_s);
    t.tv_nsec = static_cast<long>((t_s - static_cast<double>(t.tv_sec)) * 1e9);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
    }
}

std::int32_t to_counts(double value) {
    const double v = std::round(value);
    return v >= INT32_MAX ? INT32_MAX : v <= INT32_MIN ? INT32_MIN : static_cast<std::int32_t>(v);
}

}  // namespace

dc::Handshake emulated_handshake(const WireDeviceConfig& c) {
    dc::Handshake h;
    h.firmware[0] = 1;
    h.wires = static_cast<std::uint8_t>(c.wire_count);
    h.has_anchors = true;
    // The calibration id: the anchors' positions to the µm, hashed (FNV-1a).
    std::uint32_t id = 2166136261u;
    for (int w = 0; w < c.wire_count; ++w)
        for (int a = 0; a < 3; ++a) {
            const auto um = static_cast<std::int64_t>(std::llround(c.anchors_mm[w][a] * 1e3));
            for (int b = 0; b < 8; ++b) id = (id ^ static_cast<std::uint8_t>(um >> (8 * b))) * 16777619u;
        }
    h.calibration_id = id;
    h.counts_per_mm = static_cast<float>(c.encoder.counts_per_rev / (2.0 * M_PI * c.drum_radius_mm));
    h.tension_n_per_count = static_cast<float>(c.tension_sensor.resolution_n > 0.0 ? c.tension_sensor.resolution_n : 0.001);
    h.tension_sensor_max_n = static_cast<float>(2.0 * c.tension_max_n);
    h.torque_max_nm = static_cast<float>(c.motor.torque_limit_nm);
    h.tension_min_n = static_cast<float>(c.tension_min_n);
    h.tension_max_n = static_cast<float>(c.tension_max_n);
    h.drum_radius_mm = static_cast<float>(c.drum_radius_mm);
    for (int w = 0; w < c.wire_count; ++w)
        for (int a = 0; a < 3; ++a) h.anchors_mm[w][a] = static_cast<float>(c.anchors_mm[w][a]);
    return h;
}

namespace {

// What the handshake says: the truth, or the lie the fault asks for.
dc::Handshake stated_handshake(const WireDeviceConfig& c, HandshakeFault fault) {
    dc::Handshake h = emulated_handshake(c);
    switch (fault) {
        case HandshakeFault::none: break;
        case HandshakeFault::zero_wires: h.wires = 0; break;
        case HandshakeFault::tension_limits: std::swap(h.tension_min_n, h.tension_max_n); break;
        case HandshakeFault::nan_calibration: h.anchors_mm[0][0] = NAN; break;
        case HandshakeFault::far_anchor: h.anchors_mm[0][0] = 1e30f; break;  // finite, 10^27 m away
    }
    return h;
}

}  // namespace

// The finger on the simulated device, since a hello; it moves from the first command that drives
// the motors on.
struct DeviceEmulator::Session {
    SimulatedPlant plant;
    bool moving = false;
    Session(const DeviceEmulatorOptions& o, const ExplorationPath& path)
        : plant(o.device, path, o.user, o.seed, o.start_z_mm) {}
};

// Frames waiting for their time to leave (the latency fault), oldest first.
struct DeviceEmulator::Outgoing {
    static constexpr int kSlots = 512;
    struct Slot {
        double due_s = 0.0;
        std::size_t bytes = 0;
        std::uint8_t frame[dc::kMaxFrameBytes];
    };
    Slot slots[kSlots];
    int head = 0, count = 0;
};

DeviceEmulator::DeviceEmulator(const DeviceEmulatorOptions& options, const ExplorationPath& path)
    : options_(options),
      path_(path),
      handshake_(stated_handshake(options.device, options.faults.handshake)),
      loop_(dc::convert<float>(tension_loop_params(options.device))),
      core_(handshake_, &loop_),
      outgoing_(std::make_unique<Outgoing>()) {
    const std::string& link = options.link_path;
    if (options.device.wire_count < 3)
        throw Error("device " + options.device.name + ": " + std::to_string(options.device.wire_count) +
                    " wire(s): protocol " + std::to_string(dc::kProtocolVersion) +
                    " carries no wire-direction sensor, so a device on a serial line needs 3 or more wires");
    if (!(options.faults.latency_s >= 0.0 && options.faults.latency_s <= kMaxEmulatorLatencyS))
        throw Error("latency: must be in [0, " + std::to_string(static_cast<int>(kMaxEmulatorLatencyS * 1e6)) + "] us");
    const dc::Handshake emulated = emulated_handshake(options.device);
    counts_per_mm_ = emulated.counts_per_mm;
    tension_n_per_count_ = emulated.tension_n_per_count;
    struct stat st{};
    if (::lstat(link.c_str(), &st) == 0 && !S_ISLNK(st.st_mode))
        throw Error(link + ": exists and is not a link (not replaced)");
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
        throw Error(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
    terminal_ = ::ptsname(master_);
    // The emulator holds the device end open itself: the line stays up between host sessions, and
    // it is raw (no echo, no line editing) before any host sets it so.
    slave_ = ::open(terminal_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    termios t{};
    if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0) {
        const std::string why = std::strerror(errno);
        ::close(master_);
        if (slave_ >= 0) ::close(slave_);
        throw Error(terminal_ + ": cannot open: " + why);
    }
    ::cfmakeraw(&t);
    ::tcsetattr(slave_, TCSANOW, &t);
    if (S_ISLNK(st.st_mode)) ::unlink(link.c_str());  // an old emulator's link
    if (::symlink(terminal_.c_str(), link.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::close(slave_);
        ::close(master_);
        throw Error(link + ": cannot make the link: " + why);
    }
    linked_ = true;
    stats_.torque_limit_nm = options.device.motor.torque_limit_nm;
    stats_.tension_min_n = options.device.tension_min_n;
    stats_.tension_max_n = options.device.tension_max_n;
}

DeviceEmulator::~DeviceEmulator() {
    if (linked_) {
        char target[PATH_MAX] = {};
        const ssize_t n = ::readlink(options_.link_path.c_str(), target, sizeof target - 1);
        if (n > 0 && terminal_ == std::string(target, static_cast<std::size_t>(n))) ::unlink(options_.link_path.c_str());
    }
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
}

std::uint32_t DeviceEmulator::device_us(double now_s) const {
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround((now_s - start_s_) * 1e6)));
}

void DeviceEmulator::send(const std::uint8_t* frame, std::size_t n, double now_s) {
    Outgoing& q = *outgoing_;
    if (q.count == Outgoing::kSlots) {
        ++stats_.frames_not_written;
        return;
    }
    Outgoing::Slot& s = q.slots[(q.head + q.count) % Outgoing::kSlots];
    s.due_s = now_s + options_.faults.latency_s;
    s.bytes = n;
    std::memcpy(s.frame, frame, n);
    ++q.count;
    flush(now_s);
}

void DeviceEmulator::flush(double now_s) {
    Outgoing& q = *outgoing_;
    while (q.count > 0 && q.slots[q.head].due_s <= now_s) {
        const Outgoing::Slot& s = q.slots[q.head];
        if (::write(master_, s.frame, s.bytes) != static_cast<ssize_t>(s.bytes)) ++stats_.frames_not_written;
        q.head = (q.head + 1) % Outgoing::kSlots;
        --q.count;
    }
}

// One control period, as a firmware runs it: the host's bytes to the device core, the sensors
// read, the device core's step (watchdog, emergency stop, its tension loop on those readings), the
// torques to the motors, the replies and a state frame with the readings, then the physics of
// the period, the torques held.
void DeviceEmulator::period(double now_s) {
    const EmulatorFaults& f = options_.faults;
    receive(now_s);
    if (f.estop_at_s >= 0.0 && first_hello_s_ >= 0.0 && now_s - first_hello_s_ >= f.estop_at_s && !stats_.emergency_stop) {
        core_.emergency_stop();
        stats_.emergency_stop = true;
    }
    const int wires = options_.device.wire_count;
    float measured_n[dc::kMaxWires] = {};
    std::int32_t encoder[dc::kMaxWires] = {}, tension[dc::kMaxWires] = {};
    if (session_) {
        SimulatedWireDevice& device = session_->plant.device();
        DeviceReadings r;
        device.read(r);
        for (int w = 0; w < wires; ++w) {
            encoder[w] = to_counts(device.actuator(w).encoder_free_length_mm() * counts_per_mm_);
            tension[w] = to_counts(r.tension_n[w] / tension_n_per_count_);
            measured_n[w] = static_cast<float>(tension[w] * static_cast<double>(tension_n_per_count_));
        }
    }
    float torque_nm[dc::kMaxWires] = {};
    core_.control(device_us(now_s), measured_n, torque_nm);
    ++stats_.periods;
    if (session_) {
        double torques[kMaxWires] = {};
        for (int w = 0; w < wires; ++w) torques[w] = torque_nm[w];
        session_->plant.device().write_torques(std::span<const double>(torques, static_cast<std::size_t>(wires)));
        session_->moving = session_->moving || core_.driven();
    }
    send_state(now_s, encoder, tension);
    if (session_ && session_->moving) session_->plant.advance();
}

// The replies waiting and a state frame — unless the line has fallen silent.
void DeviceEmulator::send_state(double now_s, const std::int32_t* encoder, const std::int32_t* tension) {
    const EmulatorFaults& f = options_.faults;
    const bool silent = f.silent_after_s >= 0.0 && first_hello_s_ >= 0.0 && now_s - first_hello_s_ >= f.silent_after_s;
    stats_.went_silent = stats_.went_silent || silent;
    std::uint8_t out[dc::kMaxFrameBytes];
    for (std::size_t n; (n = core_.next_reply(out, sizeof out)) > 0;)
        if (!silent) send(out, n, now_s);
    // States while a session is commanded or about to be (after the hello, before the watchdog).
    if (!session_ || !core_.in_session() || (core_.status() & dc::kWatchdogTripped) || silent) return;
    const bool over_current =
        f.over_current_at_s >= 0.0 && first_hello_s_ >= 0.0 && now_s - first_hello_s_ >= f.over_current_at_s;
    stats_.over_current = stats_.over_current || over_current;
    const std::size_t n = core_.state_frame(device_us(now_s), encoder, tension, over_current ? dc::kOverCurrent : 0, out,
                                            sizeof out);
    ++stats_.states_sent;
    ++state_index_;
    if (f.drop_every > 0 && state_index_ % f.drop_every == 0) {
        ++stats_.states_dropped;
        ++stats_.states_faulty_at_end;
        return;
    }
    if (f.corrupt_every > 0 && state_index_ % f.corrupt_every == 0) {
        out[dc::kHeaderBytes + 2] ^= 0x08;  // inside the payload: the CRC fails, the framing holds
        ++stats_.states_corrupted;
        ++stats_.states_faulty_at_end;
    } else {
        stats_.states_faulty_at_end = 0;
    }
    send(out, n, now_s);
}

// What the host sent, to the device core; the first hello that starts a session puts the finger at
// its path's start (a later one — a host starting again — finds it where it is).
void DeviceEmulator::receive(double now_s) {
    std::uint8_t in[1024];
    const std::uint32_t sessions = core_.sessions();
    for (ssize_t n; (n = ::read(master_, in, sizeof in)) > 0;)
        core_.receive(in, static_cast<std::size_t>(n), device_us(now_s));
    if (core_.sessions() != sessions && !session_) {
        session_ = std::make_unique<Session>(options_, path_);
        first_hello_s_ = now_s;
    }
}

void DeviceEmulator::run(const std::atomic<bool>& stop, double seconds) {
    if (options_.realtime_priority) {
        request_fifo_priority(85);
        // On the last CPU, which `videt run` gives its haptic thread (at priority 80): a period's
        // work fits in that thread's spin, and the other CPUs carry the video thread and the
        // kernel's pseudo-terminal worker (docs/device-protocol.md, Timing).
        place_by_last_cpu(true);
        ::mlockall(MCL_CURRENT | MCL_FUTURE);  // no page faults in the loop (refused: runs as it is)
    }
    const double period_s = options_.device.control_period_s();
    const double start_s = monotonic_s();
    start_s_ = start_s;
    double next_s = start_s;
    double work_sum_us = 0.0;
    while (!stop.load(std::memory_order_relaxed)) {
        const double now = monotonic_s();
        if (seconds > 0.0 && now - start_s >= seconds) break;
        if (now >= next_s) {
            stats_.latest_period_ms = std::max(stats_.latest_period_ms, (now - next_s) * 1e3);
            if (now - next_s > period_s) {
                ++stats_.late_periods;
                if (now - next_s > 5.0 * period_s) next_s = now;  // far behind: the periods start again from now
            }
            period(now);
            const double work_us = (monotonic_s() - now) * 1e6;
            work_sum_us += work_us;
            stats_.period_work_us_max = std::max(stats_.period_work_us_max, work_us);
            next_s += period_s;
        }
        flush(monotonic_s());
        // Sleep to the next period, or to the next delayed frame if it is due first.
        double wake = next_s;
        if (outgoing_->count > 0) wake = std::min(wake, outgoing_->slots[outgoing_->head].due_s);
        sleep_until_s(wake);
    }
    stats_.seconds = monotonic_s() - start_s;
    if (stats_.periods > 0) stats_.period_work_us_mean = work_sum_us / static_cast<double>(stats_.periods);
    stats_.sessions = core_.sessions();
    stats_.commands = core_.commands();
    stats_.host_crc_errors = core_.parser().crc_errors();
    stats_.rejected_messages = core_.rejected_messages();
    stats_.watchdog_trips = core_.watchdog_trips();
    stats_.largest_commanded_torque_nm = core_.largest_commanded_torque_nm();
    stats_.largest_applied_torque_nm = core_.largest_applied_torque_nm();
    stats_.largest_commanded_tension_n = core_.largest_commanded_tension_n();
    if (session_ && session_->moving) {  // the simulated cables, once they moved
        stats_.true_tension_min_n = session_->plant.true_tension_min_n();
        stats_.true_tension_max_n = session_->plant.true_tension_max_n();
    }
}

}  // namespace videt::haptics
