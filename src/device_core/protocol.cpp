// The wire device's serial protocol (protocol.hpp, docs/device-protocol.md): CRC, frames and
// payloads. No heap, no exceptions, no library: it builds freestanding for a microcontroller.
#include "videt/device_core/protocol.hpp"

namespace videt::device_core {
namespace {

void put_u16(uint8_t* p, uint16_t v) {
    p[0] = static_cast<uint8_t>(v);
    p[1] = static_cast<uint8_t>(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void put_f32(uint8_t* p, float v) { put_u32(p, __builtin_bit_cast(uint32_t, v)); }
uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
float get_f32(const uint8_t* p) { return __builtin_bit_cast(float, get_u32(p)); }

constexpr size_t kHandshakeBytes = 40;
constexpr size_t kStateBytes = 12;    // + 8 per wire
constexpr size_t kCommandBytes = 4;   // + 4 per wire

bool valid_wires(uint8_t w) { return w >= 1 && w <= kMaxWires; }

}  // namespace

uint16_t crc16(const uint8_t* bytes, size_t n, uint16_t crc) {
    for (size_t i = 0; i < n; ++i) {
        crc = static_cast<uint16_t>(crc ^ (bytes[i] << 8));
        for (int bit = 0; bit < 8; ++bit)
            crc = static_cast<uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    }
    return crc;
}

size_t write_frame(MessageType type, uint16_t sequence, const uint8_t* payload, size_t payload_bytes,
                        uint8_t* out, size_t capacity) {
    const size_t total = kHeaderBytes + payload_bytes + kCrcBytes;
    if (payload_bytes > kMaxPayloadBytes || total > capacity) return 0;
    out[0] = kSync0;
    out[1] = kSync1;
    out[2] = kProtocolVersion;
    out[3] = static_cast<uint8_t>(type);
    put_u16(out + 4, static_cast<uint16_t>(payload_bytes));
    put_u16(out + 6, sequence);
    for (size_t i = 0; i < payload_bytes; ++i) out[kHeaderBytes + i] = payload[i];
    put_u16(out + kHeaderBytes + payload_bytes, crc16(out + 2, kHeaderBytes - 2 + payload_bytes));
    return total;
}

size_t encode(const Hello& m, uint8_t* out) {
    out[0] = m.host_protocol;
    out[1] = out[2] = out[3] = 0;
    return 4;
}

bool decode(const uint8_t* p, size_t n, Hello& m) {
    if (n != 4) return false;
    m.host_protocol = p[0];
    return true;
}

size_t encode(const Handshake& m, uint8_t* out) {
    out[0] = m.protocol;
    for (int i = 0; i < 3; ++i) out[1 + i] = m.firmware[i];
    out[4] = m.wires;
    out[5] = static_cast<uint8_t>((m.has_anchors ? 1 : 0) | (m.closes_tension_loop ? 2 : 0));
    put_u16(out + 6, 0);
    put_u32(out + 8, m.calibration_id);
    const float values[] = {m.counts_per_mm, m.tension_n_per_count, m.tension_sensor_max_n, m.torque_max_nm,
                            m.tension_min_n, m.tension_max_n,      m.drum_radius_mm};
    for (int i = 0; i < 7; ++i) put_f32(out + 12 + 4 * i, values[i]);
    size_t n = kHandshakeBytes;
    if (m.has_anchors && valid_wires(m.wires))
        for (int w = 0; w < m.wires; ++w)
            for (int a = 0; a < 3; ++a, n += 4) put_f32(out + n, m.anchors_mm[w][a]);
    return n;
}

bool decode(const uint8_t* p, size_t n, Handshake& m) {
    if (n < kHandshakeBytes) return false;
    m.protocol = p[0];
    for (int i = 0; i < 3; ++i) m.firmware[i] = p[1 + i];
    m.wires = p[4];
    m.has_anchors = (p[5] & 1) != 0;
    m.closes_tension_loop = (p[5] & 2) != 0;
    m.calibration_id = get_u32(p + 8);
    float* values[] = {&m.counts_per_mm, &m.tension_n_per_count, &m.tension_sensor_max_n, &m.torque_max_nm,
                       &m.tension_min_n, &m.tension_max_n,      &m.drum_radius_mm};
    for (int i = 0; i < 7; ++i) *values[i] = get_f32(p + 12 + 4 * i);
    const size_t anchors = m.has_anchors ? 12u * m.wires : 0u;
    if (!valid_wires(m.wires) || n != kHandshakeBytes + anchors) return false;
    for (int w = 0; w < kMaxWires; ++w)
        for (int a = 0; a < 3; ++a) m.anchors_mm[w][a] = w < m.wires && m.has_anchors ? get_f32(p + 40 + 12 * w + 4 * a) : 0.0f;
    return true;
}

size_t encode(const State& m, uint8_t* out) {
    put_u32(out, m.device_time_us);
    put_u16(out + 4, m.status);
    put_u16(out + 6, m.last_command_sequence);
    out[8] = m.wires;
    out[9] = out[10] = out[11] = 0;
    size_t n = kStateBytes;
    for (int w = 0; w < m.wires && w < kMaxWires; ++w, n += 8) {
        put_u32(out + n, static_cast<uint32_t>(m.encoder_counts[w]));
        put_u32(out + n + 4, static_cast<uint32_t>(m.tension_counts[w]));
    }
    return n;
}

bool decode(const uint8_t* p, size_t n, State& m) {
    if (n < kStateBytes || !valid_wires(p[8]) || n != kStateBytes + 8u * p[8]) return false;
    m.device_time_us = get_u32(p);
    m.status = get_u16(p + 4);
    m.last_command_sequence = get_u16(p + 6);
    m.wires = p[8];
    for (int w = 0; w < m.wires; ++w) {
        m.encoder_counts[w] = static_cast<int32_t>(get_u32(p + kStateBytes + 8 * w));
        m.tension_counts[w] = static_cast<int32_t>(get_u32(p + kStateBytes + 8 * w + 4));
    }
    return true;
}

size_t encode(const Command& m, uint8_t* out) {
    out[0] = static_cast<uint8_t>((m.enable ? 1 : 0) | (m.tension_setpoints ? 2 : 0));
    out[1] = m.wires;
    put_u16(out + 2, 0);
    size_t n = kCommandBytes;
    for (int w = 0; w < m.wires && w < kMaxWires; ++w, n += 4) put_f32(out + n, m.value[w]);
    return n;
}

bool decode(const uint8_t* p, size_t n, Command& m) {
    if (n < kCommandBytes || !valid_wires(p[1]) || n != kCommandBytes + 4u * p[1]) return false;
    m.enable = (p[0] & 1) != 0;
    m.tension_setpoints = (p[0] & 2) != 0;
    m.wires = p[1];
    for (int w = 0; w < m.wires; ++w) m.value[w] = get_f32(p + kCommandBytes + 4 * w);
    return true;
}

size_t encode(const Ack& m, uint8_t* out) {
    out[0] = static_cast<uint8_t>(m.type);
    out[1] = 0;
    put_u16(out + 2, m.sequence);
    return 4;
}

bool decode(const uint8_t* p, size_t n, Ack& m) {
    if (n != 4) return false;
    m.type = static_cast<MessageType>(p[0]);
    m.sequence = get_u16(p + 2);
    return true;
}

size_t encode(const Fault& m, uint8_t* out) {
    out[0] = static_cast<uint8_t>(m.code);
    out[1] = m.wire;
    put_u16(out + 2, 0);
    put_f32(out + 4, m.value);
    return 8;
}

bool decode(const uint8_t* p, size_t n, Fault& m) {
    if (n != 8 || p[0] < 1 || p[0] > 4) return false;
    m.code = static_cast<FaultCode>(p[0]);
    m.wire = p[1];
    m.value = get_f32(p + 4);
    return true;
}

bool FrameParser::feed(uint8_t byte) {
    switch (stage_) {
        case Stage::sync0:
            if (byte == kSync0) {
                buffer_[0] = byte;
                stage_ = Stage::sync1;
            } else {
                ++skipped_bytes_;
            }
            return false;
        case Stage::sync1:
            if (byte == kSync1) {
                buffer_[1] = byte;
                have_ = 2;
                stage_ = Stage::header;
            } else {
                ++skipped_bytes_;
                stage_ = byte == kSync0 ? Stage::sync1 : Stage::sync0;
            }
            return false;
        case Stage::header:
            buffer_[have_++] = byte;
            if (have_ < kHeaderBytes) return false;
            need_ = kHeaderBytes + get_u16(buffer_ + 4) + kCrcBytes;
            if (need_ > kMaxFrameBytes) {  // no such frame: look for the next sync
                ++bad_lengths_;
                stage_ = Stage::sync0;
                return false;
            }
            stage_ = Stage::body;
            return false;
        case Stage::body:
            buffer_[have_++] = byte;
            if (have_ < need_) return false;
            stage_ = Stage::sync0;
            {
                const size_t payload_bytes = need_ - kHeaderBytes - kCrcBytes;
                const uint16_t sent = get_u16(buffer_ + need_ - kCrcBytes);
                if (crc16(buffer_ + 2, need_ - 2 - kCrcBytes) != sent) {
                    ++crc_errors_;
                    return false;
                }
                frame_.version = buffer_[2];
                frame_.type = static_cast<MessageType>(buffer_[3]);
                frame_.sequence = get_u16(buffer_ + 6);
                frame_.payload = buffer_ + kHeaderBytes;
                frame_.payload_bytes = payload_bytes;
                ++frames_;
                return true;
            }
    }
    return false;
}

}  // namespace videt::device_core
