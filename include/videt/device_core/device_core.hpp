#pragma once
// DeviceCore: the device side of the serial protocol (protocol.hpp, docs/device-protocol.md) as a
// firmware uses it — framing and CRC of what the host sends, the handshake, the watchdog, the
// emergency stop and the clamping of every command to the device's own limits. No heap, no
// exceptions, no RTTI, no threads: the firmware's loop feeds it the bytes it received, asks it
// each control period for the torques to apply, and sends what it gives back.
//
// A device that closes its tension loop itself (a TensionLoop, the same algorithm as the host's)
// takes commands of tension set-points: each period its loop turns them and the measured
// tensions into torques. Otherwise commands carry the torques.
//
// Safety: before a hello, after the watchdog trips (no valid command for kWatchdogUs) and while
// a command says disable, every wire ramps to its minimum holding torque (tension_min_n at the
// drum) and never above; a new hello starts a session again. An emergency stop sets every torque
// to 0 at once and holds it until release_emergency_stop(). Whatever the host sends, no applied
// torque exceeds torque_max_nm, and a non-finite one is the holding torque (a non-finite
// set-point: t_min). A command is taken whatever its sequence number (only echoed in the state):
// a host failing sends its last disable from a frame made beforehand (docs/device-protocol.md).
#include <stddef.h>
#include <stdint.h>

#include "videt/device_core/protocol.hpp"
#include "videt/device_core/tension_loop.hpp"

namespace videt::device_core {

class DeviceCore {
public:
    // `description`: what the handshake says (wires, calibration, limits); its values are the
    // firmware's own and are trusted. `tension_loop`: the device's own tension loop (its gains and
    // per-period coefficients; null: none) — the handshake then says the device closes it.
    explicit DeviceCore(const Handshake& description, const TensionLoopParams<float>* tension_loop = nullptr);

    // Bytes received from the host, in any pieces, at device time now_us.
    void receive(const uint8_t* bytes, size_t n, uint32_t now_us);
    // Once per control period: runs the watchdog and writes the torque to apply to each wire
    // (wires() values, N·m) into torque_nm. measured_tension_n (wires() values, N; null on a
    // device without its own tension loop) feeds the loop.
    void control(uint32_t now_us, const float* measured_tension_n, float* torque_nm);
    // The firmware's emergency-stop input: torques 0 at once, latched until released.
    void emergency_stop();
    void release_emergency_stop();

    // The next reply to send (handshake, ack, fault), in the order they arose; 0: none waiting.
    size_t next_reply(uint8_t* out, size_t capacity);
    // A state frame with the sensors' raw readings (wires() each) and the status flags (plus the
    // firmware's own, e.g. kOverCurrent, in extra_status).
    size_t state_frame(uint32_t now_us, const int32_t* encoder_counts, const int32_t* tension_counts,
                            uint16_t extra_status, uint8_t* out, size_t capacity);

    int wires() const { return description_.wires; }
    bool commanded() const { return session_ && !watchdog_tripped_ && !estop_; }
    bool in_session() const { return session_; }  // a hello started one (the watchdog may have tripped since)
    bool driven() const { return commanded() && enabled_; }  // the host's torques drive the motors
    uint32_t sessions() const { return sessions_; }  // hellos that started a session
    uint16_t status() const;
    const FrameParser& parser() const { return parser_; }
    // Frames the parser found valid that were not a message the device takes (unknown type,
    // wrong length or values).
    uint32_t rejected_messages() const { return rejected_; }
    uint32_t commands() const { return commands_; }
    uint32_t watchdog_trips() const { return watchdog_trips_; }
    // The largest |torque| a command asked for, and the largest applied (never above torque_max_nm).
    float largest_commanded_torque_nm() const { return largest_commanded_nm_; }
    float largest_applied_torque_nm() const { return largest_applied_nm_; }
    float holding_torque_nm() const { return holding_nm_; }
    // The largest tension set-point a command asked for, N (applied clamped to [t_min, t_max]).
    float largest_commanded_tension_n() const { return largest_setpoint_n_; }
    bool closes_tension_loop() const { return description_.closes_tension_loop; }

private:
    void take(const Frame& f, uint32_t now_us);
    void queue(MessageType type, const uint8_t* payload, size_t n);
    void queue_fault(FaultCode code, uint8_t wire, float value);

    struct Reply {
        MessageType type = MessageType::ack;
        uint8_t payload[kMaxPayloadBytes] = {};
        size_t bytes = 0;
    };
    static constexpr int kReplies = 4;

    Handshake description_;
    FrameParser parser_;
    float holding_nm_ = 0;
    bool session_ = false, watchdog_tripped_ = false, estop_ = false, clamped_ = false, enabled_ = false;
    bool tension_mode_ = false;  // the last command carried set-points
    TensionLoop<float, kMaxWires> loop_;
    bool loop_running_ = false;
    uint32_t last_command_us_ = 0, last_control_us_ = 0;
    bool controlled_once_ = false;
    uint16_t last_command_sequence_ = 0, sequence_ = 0;
    float commanded_nm_[kMaxWires] = {};
    float applied_nm_[kMaxWires] = {};
    Reply replies_[kReplies];
    int reply_head_ = 0, reply_count_ = 0;
    uint32_t rejected_ = 0, commands_ = 0, watchdog_trips_ = 0, sessions_ = 0;
    float largest_commanded_nm_ = 0, largest_applied_nm_ = 0, largest_setpoint_n_ = 0;
    float setpoint_n_[kMaxWires] = {};
};

// How fast a wire goes to its holding torque when the device stops being commanded: the whole
// torque range in 50 ms.
inline constexpr float kHoldRampSeconds = 0.05f;

}  // namespace videt::device_core
