#pragma once
// The wire device's serial protocol, version 1 (docs/device-protocol.md): framing, CRC-16 and
// the messages, shared by the host driver and the device core. Portable C++20 with no heap, no
// exceptions, no RTTI, no threads and no library beyond the compiler's own <stdint.h> and
// <stddef.h> (a bare arm-none-eabi-g++ has no C++ headers), so that a
// microcontroller firmware compiles it unchanged (CI builds it for Cortex-M, -ffreestanding).
//
// A frame: sync 0xA5 0x5A, version, type, payload length (u16), sequence (u16), the payload, then
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) of everything after the sync up to the CRC.
// All little-endian. Units: N, N·m, mm, µs.
#include <stddef.h>
#include <stdint.h>

namespace videt::device_core {

inline constexpr uint8_t kProtocolVersion = 1;
inline constexpr uint8_t kSync0 = 0xA5, kSync1 = 0x5A;
inline constexpr size_t kHeaderBytes = 8, kCrcBytes = 2;
inline constexpr size_t kMaxPayloadBytes = 128;
inline constexpr size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;
inline constexpr int kMaxWires = 4;

enum class MessageType : uint8_t {
    hello = 0x01,      // host → device: start (or restart) a session
    handshake = 0x02,  // device → host: who it is, its calibration and limits
    ack = 0x03,        // device → host: a message taken (its type and sequence)
    state = 0x10,      // device → host, every period: encoders, tensions, status
    command = 0x20,    // host → device, every period: a torque per wire
    fault = 0x30,      // device → host: what went wrong
};

// Status flags of a state message.
enum StatusFlag : uint16_t {
    kOverCurrent = 1u << 0,
    kEmergencyStop = 1u << 1,
    kWatchdogTripped = 1u << 2,  // no valid command for kWatchdogUs: holding at minimum tension
    kNotCommanded = 1u << 3,     // no session yet (waiting for hello) or after the watchdog
    kCommandClamped = 1u << 4,   // the last command had a torque beyond the limit (applied clamped)
};
// The flags protocol 1 defines; a state with any other bit set comes from a device this host
// cannot judge (docs/device-protocol.md, "Status flags").
inline constexpr uint16_t kDefinedStatusFlags = kOverCurrent | kEmergencyStop | kWatchdogTripped | kNotCommanded | kCommandClamped;
// The flags that say the hardware is not safe to drive: the host disables it and ends the session
// (device_fault). The emergency stop has its own ending; the watchdog, "not commanded" and
// "clamped" are states of a safe device.
inline constexpr uint16_t kUnsafeHardwareFlags = kOverCurrent;

enum class FaultCode : uint8_t {
    watchdog = 1,         // no valid command for kWatchdogUs
    emergency_stop = 2,
    bad_command = 3,      // a command with the wrong wire count or before the handshake
    version = 4,          // the host speaks another protocol version
};

// If no valid command arrives for this long, the device holds every wire at its minimum tension.
inline constexpr uint32_t kWatchdogUs = 20000;

struct Hello {
    uint8_t host_protocol = kProtocolVersion;
};

struct Handshake {
    uint8_t protocol = kProtocolVersion;
    uint8_t firmware[3] = {0, 0, 0};  // major, minor, patch
    uint8_t wires = 0;
    bool has_anchors = false;             // false: the host looks the calibration id up (a device file)
    bool closes_tension_loop = false;     // the device runs its own tension loop: commands may carry tension set-points
    uint32_t calibration_id = 0;
    float counts_per_mm = 0;              // encoder counts per mm of wire
    float tension_n_per_count = 0;        // tension sensor scale
    float tension_sensor_max_n = 0;       // the sensor's range
    float torque_max_nm = 0;
    float tension_min_n = 0, tension_max_n = 0;
    float drum_radius_mm = 0;
    float anchors_mm[kMaxWires][3] = {};  // with has_anchors
};

struct State {
    uint32_t device_time_us = 0;
    uint16_t status = 0;
    uint16_t last_command_sequence = 0;  // the newest command's sequence (for the round trip)
    uint8_t wires = 0;
    int32_t encoder_counts[kMaxWires] = {};
    int32_t tension_counts[kMaxWires] = {};
};

struct Command {
    bool enable = true;              // false: hold at minimum tension
    uint8_t wires = 0;
    float value[kMaxWires] = {};     // per wire: motor torque (N·m), or tension set-point (N) with tension_setpoints
    bool tension_setpoints = false;  // for a device that closes its tension loop itself
};

struct Ack {
    MessageType type = MessageType::hello;
    uint16_t sequence = 0;
};

struct Fault {
    FaultCode code = FaultCode::watchdog;
    uint8_t wire = 0;
    float value = 0;
};

// CRC-16/CCITT-FALSE over bytes, continuing from crc (start with 0xFFFF).
uint16_t crc16(const uint8_t* bytes, size_t n, uint16_t crc = 0xFFFF);

// Writes one frame into out (capacity bytes); returns its length, 0 when it does not fit.
size_t write_frame(MessageType type, uint16_t sequence, const uint8_t* payload, size_t payload_bytes,
                        uint8_t* out, size_t capacity);

// Payloads: encode into out (at least kMaxPayloadBytes), returning the length; decode from a
// payload, returning false when its length or values are not those of the message.
size_t encode(const Hello& m, uint8_t* out);
size_t encode(const Handshake& m, uint8_t* out);
size_t encode(const State& m, uint8_t* out);
size_t encode(const Command& m, uint8_t* out);
size_t encode(const Ack& m, uint8_t* out);
size_t encode(const Fault& m, uint8_t* out);
bool decode(const uint8_t* payload, size_t n, Hello& m);
bool decode(const uint8_t* payload, size_t n, Handshake& m);
bool decode(const uint8_t* payload, size_t n, State& m);
bool decode(const uint8_t* payload, size_t n, Command& m);
bool decode(const uint8_t* payload, size_t n, Ack& m);
bool decode(const uint8_t* payload, size_t n, Fault& m);

// A frame as the parser found it (payload valid until the next byte is fed).
struct Frame {
    uint8_t version = 0;
    MessageType type = MessageType::hello;
    uint16_t sequence = 0;
    const uint8_t* payload = nullptr;
    size_t payload_bytes = 0;
};

// Finds frames in a byte stream, one byte at a time: resynchronises on the sync marker after
// noise, drops frames whose CRC fails or whose length is impossible, and counts both.
class FrameParser {
public:
    // Feeds one byte; returns true when it completed a valid frame (then frame() holds it).
    bool feed(uint8_t byte);
    const Frame& frame() const { return frame_; }
    uint32_t frames() const { return frames_; }
    uint32_t crc_errors() const { return crc_errors_; }
    uint32_t bad_lengths() const { return bad_lengths_; }
    uint32_t skipped_bytes() const { return skipped_bytes_; }  // outside any frame (noise)

private:
    enum class Stage : uint8_t { sync0, sync1, header, body };
    Stage stage_ = Stage::sync0;
    uint8_t buffer_[kMaxFrameBytes] = {};
    size_t have_ = 0, need_ = 0;
    Frame frame_;
    uint32_t frames_ = 0, crc_errors_ = 0, bad_lengths_ = 0, skipped_bytes_ = 0;
};

// Whether a float is finite (no <cmath> in a freestanding build).
constexpr bool finite(float x) { return x == x && x - x == 0.0f; }

}  // namespace videt::device_core
