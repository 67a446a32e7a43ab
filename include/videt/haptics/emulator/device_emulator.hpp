#pragma once
// DeviceEmulator: a wire device on the far end of a serial line, for testing the whole path
// without hardware. It opens a pseudo-terminal, links its device end at a path the host opens
// (`videt run --device serial:PATH`), and runs, in real time at the device's control rate, what a
// physical device and its user would: the device core (device_core/: framing, handshake,
// watchdog, clamping), the simulated motors, cables and sensors, and the virtual user's arm and
// finger (SimulatedPlant). The host keeps only what a PC has: contact, proxy and controller.
//
// Each period, as a firmware would: the host's bytes go to the device core; the sensors are read
// — encoders (free wire length, counts_per_mm), tension sensors (resolution steps); the device
// core's step runs the device's own tension loop on those readings (the host sends tension
// set-points) and gives the motor torques; the state frame goes back; then one period of physics
// (in physics sub-steps), the torques held. The finger waits at its path's start until the first
// command that drives the motors, then follows its path; a later session (the host saying hello
// again) finds it where it is. Faults to inject: corrupt or dropped state frames, latency,
// silence, an emergency stop, a handshake that lies.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "videt/device_core/device_core.hpp"
#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/user/exploration_path.hpp"
#include "videt/haptics/user/virtual_user.hpp"

namespace videt::haptics {

// A handshake that states impossible values (the host must refuse it).
enum class HandshakeFault { none, zero_wires, tension_limits, nan_calibration, far_anchor };

struct EmulatorFaults {
    int corrupt_every = 0;           // flip one bit in every N-th state frame (its CRC fails); 0: none
    int drop_every = 0;              // leave out every N-th state frame; 0: none
    double latency_s = 0.0;          // every frame leaves this much later, s (at most kMaxEmulatorLatencyS)
    double silent_after_s = -1.0;    // send nothing this long after the first hello, s (0: never answer); < 0: never
    double estop_at_s = -1.0;        // the emergency stop is pressed this long after the first hello, s; < 0: never
    // From this long after the first hello, every state flags over-current (the motors as
    // commanded: what is tested is the host's answer), s; < 0: never.
    double over_current_at_s = -1.0;
    HandshakeFault handshake = HandshakeFault::none;
};

inline constexpr double kMaxEmulatorLatencyS = 0.1;

struct DeviceEmulatorOptions {
    std::string link_path;           // the symbolic link to the line's device end (replaces an old link, never a file)
    WireDeviceConfig device;
    VirtualUserParams user;
    double start_z_mm = 30.0;        // the finger's start above the relief's base, mm
    std::uint64_t seed = 1;          // sensor noise
    EmulatorFaults faults;
    // Ask for SCHED_FIFO 85 on the last CPU (the one `videt run` gives its haptic thread, at 80:
    // a period's work fits in that thread's spin; the other CPUs carry the video thread and the
    // kernel's pseudo-terminal worker) and lock the memory.
    bool realtime_priority = true;
};

// What the emulator saw and did.
struct EmulatorStatistics {
    double seconds = 0.0;                   // running
    std::int64_t periods = 0, late_periods = 0;  // control periods run; of them, begun more than a period late
    double latest_period_ms = 0.0;          // the most a period began after its time
    double period_work_us_mean = 0.0, period_work_us_max = 0.0;  // the time one period's work takes
    std::int64_t sessions = 0;              // hellos that started a session (again after a watchdog trip)
    std::int64_t commands = 0;              // valid commands taken
    std::int64_t host_crc_errors = 0;       // frames from the host whose CRC failed
    std::int64_t rejected_messages = 0;     // valid frames that were not a message the device takes
    std::int64_t watchdog_trips = 0;
    std::int64_t states_sent = 0;           // state frames made (including those dropped or corrupted)
    std::int64_t states_corrupted = 0, states_dropped = 0;
    // Of those, the ones after the last whole state: no later frame shows the host their gap.
    std::int64_t states_faulty_at_end = 0;
    std::int64_t frames_not_written = 0;    // the line would not take them
    bool emergency_stop = false, went_silent = false, over_current = false;
    // The largest |torque| a command asked for, the largest applied to a motor, and the limit, N·m.
    double largest_commanded_torque_nm = 0.0, largest_applied_torque_nm = 0.0, torque_limit_nm = 0.0;
    // The largest tension set-point a command asked for, and the limits it is held within, N.
    double largest_commanded_tension_n = 0.0, tension_min_n = 0.0, tension_max_n = 0.0;
    double true_tension_min_n = 0.0, true_tension_max_n = 0.0;  // the simulated cables, N
};

// The handshake a device of this configuration sends: its anchors, limits, the encoders' counts
// per mm of wire (counts_per_rev over the drum's circumference) and the tension sensors' step
// (resolution_n) and range (twice tension_max_n).
device_core::Handshake emulated_handshake(const WireDeviceConfig& device);

class DeviceEmulator {
public:
    // Opens the pseudo-terminal and makes the link. Throws videt::Error naming the link path or
    // the device: a path that exists and is not a link, a folder that does not exist, a device
    // the protocol cannot carry (one wire: protocol 1 has no direction sensor).
    DeviceEmulator(const DeviceEmulatorOptions& options, const ExplorationPath& path);
    ~DeviceEmulator();  // removes the link
    DeviceEmulator(const DeviceEmulator&) = delete;
    DeviceEmulator& operator=(const DeviceEmulator&) = delete;

    const std::string& terminal() const { return terminal_; }  // the pseudo-terminal's device end (/dev/pts/N)

    // Runs in real time on the calling thread until `stop` is set or `seconds` pass (0: no limit).
    // Throws videt::Error if the simulated plant goes non-finite.
    void run(const std::atomic<bool>& stop, double seconds);

    EmulatorStatistics statistics() const { return stats_; }

private:
    struct Session;
    struct Outgoing;
    void period(double now_s);
    void receive(double now_s);
    void send_state(double now_s, const std::int32_t* encoder, const std::int32_t* tension);
    std::uint32_t device_us(double now_s) const;
    void send(const std::uint8_t* frame, std::size_t n, double now_s);
    void flush(double now_s);

    DeviceEmulatorOptions options_;
    ExplorationPath path_;
    device_core::Handshake handshake_;
    device_core::TensionLoopParams<float> loop_;  // the device's own tension loop
    device_core::DeviceCore core_;
    std::unique_ptr<Session> session_;  // the finger on the simulated device, since the first hello
    std::unique_ptr<Outgoing> outgoing_;
    int master_ = -1, slave_ = -1;
    std::string terminal_;
    bool linked_ = false;
    double counts_per_mm_ = 0.0, tension_n_per_count_ = 0.0;
    double first_hello_s_ = -1.0, start_s_ = 0.0;
    std::int64_t state_index_ = 0;
    EmulatorStatistics stats_;
};

}  // namespace videt::haptics
