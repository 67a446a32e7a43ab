// The device side of the serial protocol (device_core.hpp). Freestanding: no heap, no exceptions.
#include "videt/device_core/device_core.hpp"

namespace videt::device_core {
namespace {

float magnitude(float x) { return x < 0 ? -x : x; }
float clamp(float x, float lo, float hi) { return x < lo ? lo : x > hi ? hi : x; }

}  // namespace

namespace {

TensionLoopParams<float> loop_params_or_none(const TensionLoopParams<float>* p) {
    TensionLoopParams<float> none;
    return p ? *p : none;
}

}  // namespace

DeviceCore::DeviceCore(const Handshake& description, const TensionLoopParams<float>* tension_loop)
    : description_(description), loop_(loop_params_or_none(tension_loop)) {
    description_.closes_tension_loop = tension_loop != nullptr;
    holding_nm_ = description.tension_min_n * description.drum_radius_mm * 1e-3f;
    if (holding_nm_ > description.torque_max_nm) holding_nm_ = description.torque_max_nm;
}

void DeviceCore::receive(const uint8_t* bytes, size_t n, uint32_t now_us) {
    for (size_t i = 0; i < n; ++i)
        if (parser_.feed(bytes[i])) take(parser_.frame(), now_us);
}

void DeviceCore::take(const Frame& f, uint32_t now_us) {
    if (f.type == MessageType::hello) {
        Hello hello;
        if (!decode(f.payload, f.payload_bytes, hello)) {
            ++rejected_;
            return;
        }
        uint8_t payload[kMaxPayloadBytes];
        queue(MessageType::handshake, payload, encode(description_, payload));
        if (hello.host_protocol != kProtocolVersion) {  // the host is told, and nothing starts
            queue_fault(FaultCode::version, 0, static_cast<float>(hello.host_protocol));
            return;
        }
        session_ = true;
        ++sessions_;
        watchdog_tripped_ = false;
        enabled_ = false;  // holding until the first command
        last_command_us_ = now_us;
        for (int w = 0; w < kMaxWires; ++w) commanded_nm_[w] = holding_nm_;
        return;
    }
    if (f.type != MessageType::command) {
        ++rejected_;
        return;
    }
    Command c;
    if (!decode(f.payload, f.payload_bytes, c) || c.wires != description_.wires ||
        (c.tension_setpoints && !description_.closes_tension_loop)) {
        ++rejected_;
        queue_fault(FaultCode::bad_command, c.wires, static_cast<float>(f.payload_bytes));
        return;
    }
    if (!session_ || watchdog_tripped_) {  // a command outside a session starts nothing
        ++rejected_;
        queue_fault(FaultCode::bad_command, 0, 0.0f);
        return;
    }
    ++commands_;
    last_command_us_ = now_us;
    last_command_sequence_ = f.sequence;
    enabled_ = c.enable;
    clamped_ = false;
    tension_mode_ = c.tension_setpoints;
    if (tension_mode_) {  // the loop clamps them to [t_min, t_max] (a non-finite one: t_min)
        for (int w = 0; w < c.wires; ++w) {
            const float t = c.value[w];
            setpoint_n_[w] = t;
            if (finite(t) && magnitude(t) > largest_setpoint_n_) largest_setpoint_n_ = magnitude(t);
            clamped_ = clamped_ || !finite(t) || t < description_.tension_min_n || t > description_.tension_max_n;
        }
        return;
    }
    const float limit = description_.torque_max_nm;
    for (int w = 0; w < c.wires; ++w) {
        const float t = c.value[w];
        if (!finite(t)) {
            commanded_nm_[w] = holding_nm_;
            clamped_ = true;
            continue;
        }
        if (magnitude(t) > largest_commanded_nm_) largest_commanded_nm_ = magnitude(t);
        commanded_nm_[w] = clamp(t, -limit, limit);
        clamped_ = clamped_ || commanded_nm_[w] != t;
    }
}

void DeviceCore::control(uint32_t now_us, const float* measured_tension_n, float* torque_nm) {
    const float dt_s = controlled_once_ ? static_cast<float>(now_us - last_control_us_) * 1e-6f : 0.0f;
    controlled_once_ = true;
    last_control_us_ = now_us;
    if (session_ && !watchdog_tripped_ && now_us - last_command_us_ > kWatchdogUs) {
        watchdog_tripped_ = true;
        ++watchdog_trips_;
        queue_fault(FaultCode::watchdog, 0, static_cast<float>(now_us - last_command_us_) * 1e-3f);
    }
    const float step = description_.torque_max_nm / kHoldRampSeconds * dt_s;  // how far a held wire moves now
    const bool looping = driven() && tension_mode_ && measured_tension_n != nullptr;
    if (looping) {  // the device's own tension loop, started afresh after any pause
        if (!loop_running_) loop_.reset();
        float measured[kMaxWires] = {}, used[kMaxWires];
        for (int w = 0; w < description_.wires; ++w) measured[w] = measured_tension_n[w];
        loop_.update(setpoint_n_, measured, commanded_nm_, used);
    }
    loop_running_ = looping;
    const float limit = description_.torque_max_nm;
    for (int w = 0; w < description_.wires; ++w) {
        float& a = applied_nm_[w];
        if (estop_) {
            a = 0.0f;
        } else if (driven() && (!tension_mode_ || looping)) {
            a = clamp(commanded_nm_[w], -limit, limit);
        } else {  // toward the holding torque, never past it
            a = a < holding_nm_ ? (a + step < holding_nm_ ? a + step : holding_nm_)
                                : (a - step > holding_nm_ ? a - step : holding_nm_);
        }
        if (magnitude(a) > largest_applied_nm_) largest_applied_nm_ = magnitude(a);
        torque_nm[w] = a;
    }
}

void DeviceCore::emergency_stop() {
    if (!estop_) queue_fault(FaultCode::emergency_stop, 0, 0.0f);
    estop_ = true;
    for (float& a : applied_nm_) a = 0.0f;
}

void DeviceCore::release_emergency_stop() { estop_ = false; }

uint16_t DeviceCore::status() const {
    uint16_t s = 0;
    if (estop_) s |= kEmergencyStop;
    if (watchdog_tripped_) s |= kWatchdogTripped;
    if (!commanded()) s |= kNotCommanded;
    if (clamped_) s |= kCommandClamped;
    return s;
}

void DeviceCore::queue(MessageType type, const uint8_t* payload, size_t n) {
    if (reply_count_ == kReplies) {  // the oldest goes: the host sees the newest faults
        reply_head_ = (reply_head_ + 1) % kReplies;
        --reply_count_;
    }
    Reply& r = replies_[(reply_head_ + reply_count_) % kReplies];
    r.type = type;
    r.bytes = n;
    for (size_t i = 0; i < n; ++i) r.payload[i] = payload[i];
    ++reply_count_;
}

void DeviceCore::queue_fault(FaultCode code, uint8_t wire, float value) {
    uint8_t payload[kMaxPayloadBytes];
    queue(MessageType::fault, payload, encode(Fault{code, wire, value}, payload));
}

size_t DeviceCore::next_reply(uint8_t* out, size_t capacity) {
    if (reply_count_ == 0) return 0;
    const Reply& r = replies_[reply_head_];
    const size_t n = write_frame(r.type, sequence_, r.payload, r.bytes, out, capacity);
    if (n == 0) return 0;
    ++sequence_;
    reply_head_ = (reply_head_ + 1) % kReplies;
    --reply_count_;
    return n;
}

size_t DeviceCore::state_frame(uint32_t now_us, const int32_t* encoder_counts,
                                    const int32_t* tension_counts, uint16_t extra_status, uint8_t* out,
                                    size_t capacity) {
    State s;
    s.device_time_us = now_us;
    s.status = static_cast<uint16_t>(status() | extra_status);
    s.last_command_sequence = last_command_sequence_;
    s.wires = description_.wires;
    for (int w = 0; w < s.wires; ++w) {
        s.encoder_counts[w] = encoder_counts[w];
        s.tension_counts[w] = tension_counts[w];
    }
    uint8_t payload[kMaxPayloadBytes];
    const size_t n = write_frame(MessageType::state, sequence_, payload, encode(s, payload), out, capacity);
    if (n) ++sequence_;
    return n;
}

}  // namespace videt::device_core
