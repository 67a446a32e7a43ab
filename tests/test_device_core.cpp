// The wire device's serial protocol and the device core (device_core/, docs/device-protocol.md):
// CRC-16/CCITT-FALSE against its check value, every message encoded and decoded back, the frame
// parser through noise, corruption and impossible lengths (each counted), and the device side's
// safety — handshake, version mismatch, clamping, the watchdog's ramp to the holding torque, the
// emergency stop — including random bytes thrown at it: no applied torque ever leaves the limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "videt/device_core/device_core.hpp"
#include "videt/haptics/control/tension_controller.hpp"

namespace videt::device_core {
namespace {

std::vector<uint8_t> frame_of(MessageType type, uint16_t sequence, const uint8_t* payload, size_t n) {
    std::vector<uint8_t> out(kMaxFrameBytes);
    out.resize(write_frame(type, sequence, payload, n, out.data(), out.size()));
    return out;
}

template <typename M>
std::vector<uint8_t> message_frame(MessageType type, const M& m, uint16_t sequence = 0) {
    uint8_t payload[kMaxPayloadBytes];
    return frame_of(type, sequence, payload, encode(m, payload));
}

// Every frame a parser finds in `bytes`.
std::vector<Frame> parse_all(FrameParser& p, const std::vector<uint8_t>& bytes, std::vector<std::vector<uint8_t>>* payloads) {
    std::vector<Frame> frames;
    for (uint8_t b : bytes)
        if (p.feed(b)) {
            frames.push_back(p.frame());
            if (payloads) payloads->emplace_back(p.frame().payload, p.frame().payload + p.frame().payload_bytes);
        }
    return frames;
}

Handshake three_wire() {
    Handshake h;
    h.firmware[0] = 1;
    h.firmware[1] = 2;
    h.firmware[2] = 3;
    h.wires = 3;
    h.has_anchors = true;
    h.calibration_id = 0xC0FFEE;
    h.counts_per_mm = 40.0f;
    h.tension_n_per_count = 0.01f;
    h.tension_sensor_max_n = 30.0f;
    h.torque_max_nm = 0.15f;
    h.tension_min_n = 0.25f;
    h.tension_max_n = 20.0f;
    h.drum_radius_mm = 6.0f;
    const float anchors[3][3] = {{80, 360, 100}, {-180, -90, 100}, {340, -90, 100}};
    for (int w = 0; w < 3; ++w)
        for (int a = 0; a < 3; ++a) h.anchors_mm[w][a] = anchors[w][a];
    return h;
}

TEST(Crc16, MatchesTheCcittFalseCheckValue) {
    const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    EXPECT_EQ(crc16(check, 9), 0x29B1);  // the catalogue's check value of CRC-16/CCITT-FALSE
    EXPECT_EQ(crc16(check + 4, 5, crc16(check, 4)), 0x29B1) << "it continues across pieces";
}

TEST(Messages, EveryMessageDecodesBackToItself) {
    uint8_t p[kMaxPayloadBytes];
    const Handshake h = three_wire();
    Handshake h2;
    ASSERT_TRUE(decode(p, encode(h, p), h2));
    EXPECT_EQ(h2.wires, 3);
    EXPECT_EQ(h2.calibration_id, 0xC0FFEEu);
    EXPECT_EQ(h2.firmware[2], 3);
    EXPECT_FLOAT_EQ(h2.torque_max_nm, 0.15f);
    EXPECT_FLOAT_EQ(h2.anchors_mm[2][0], 340.0f);
    EXPECT_EQ(encode(h, p), 40u + 36u);
    State s;
    s.device_time_us = 123456789;
    s.status = kEmergencyStop | kOverCurrent;
    s.last_command_sequence = 65535;
    s.wires = 4;
    for (int w = 0; w < 4; ++w) {
        s.encoder_counts[w] = -1000000 * (w + 1);
        s.tension_counts[w] = 7 * w;
    }
    State s2;
    ASSERT_TRUE(decode(p, encode(s, p), s2));
    EXPECT_EQ(s2.device_time_us, s.device_time_us);
    EXPECT_EQ(s2.status, s.status);
    EXPECT_EQ(s2.last_command_sequence, 65535);
    EXPECT_EQ(s2.encoder_counts[3], -4000000);
    EXPECT_EQ(s2.tension_counts[2], 14);
    Command c;
    c.wires = 3;
    c.enable = false;
    c.value[1] = -0.125f;
    Command c2;
    ASSERT_TRUE(decode(p, encode(c, p), c2));
    EXPECT_FALSE(c2.enable);
    EXPECT_EQ(c2.value[1], -0.125f);
    Fault f{FaultCode::emergency_stop, 2, 1.5f}, f2;
    ASSERT_TRUE(decode(p, encode(f, p), f2));
    EXPECT_EQ(f2.code, FaultCode::emergency_stop);
    EXPECT_EQ(f2.wire, 2);
    Ack a{MessageType::command, 4321}, a2;
    ASSERT_TRUE(decode(p, encode(a, p), a2));
    EXPECT_EQ(a2.sequence, 4321);
    // Wrong lengths and impossible wire counts are refused.
    EXPECT_FALSE(decode(p, encode(c, p) - 1, c2));
    p[1] = 0;  // zero wires
    EXPECT_FALSE(decode(p, 4, c2));
    EXPECT_FALSE(decode(p, 3, s2));
    Handshake bad = h;
    bad.wires = 5;
    EXPECT_FALSE(decode(p, encode(bad, p), h2));
}

TEST(FrameParser, FindsFramesThroughNoiseAndCountsWhatItDrops) {
    std::vector<uint8_t> stream = {0x00, 0xA5, 0x11, 0xA5};  // noise, a false sync start
    const auto good = message_frame(MessageType::command, Command{true, 3, {0.1f, 0.2f, 0.3f}}, 7);
    stream.insert(stream.end(), good.begin(), good.end());
    auto corrupt = good;
    corrupt[10] ^= 0x40;  // one payload bit
    stream.insert(stream.end(), corrupt.begin(), corrupt.end());
    const uint8_t impossible[] = {0xA5, 0x5A, 1, 0x20, 0xFF, 0xFF, 0, 0};  // a 65535-byte payload
    stream.insert(stream.end(), impossible, impossible + 8);
    stream.insert(stream.end(), good.begin(), good.end());
    FrameParser p;
    std::vector<std::vector<uint8_t>> payloads;
    const auto frames = parse_all(p, stream, &payloads);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].type, MessageType::command);
    EXPECT_EQ(frames[0].sequence, 7);
    Command c;
    ASSERT_TRUE(decode(payloads[1].data(), payloads[1].size(), c));
    EXPECT_FLOAT_EQ(c.value[2], 0.3f);
    EXPECT_EQ(p.frames(), 2u);
    EXPECT_EQ(p.crc_errors(), 1u);
    EXPECT_EQ(p.bad_lengths(), 1u);
    EXPECT_GE(p.skipped_bytes(), 2u);
}

// A device core with a session started: the hello answered by the handshake (kept).
struct Session {
    DeviceCore core;
    Handshake handshake;
    uint32_t now_us = 0;
    uint16_t sequence = 0;
    float torque[kMaxWires] = {};
    explicit Session(const TensionLoopParams<float>* loop = nullptr) : core(three_wire(), loop) {
        send(message_frame(MessageType::hello, Hello{}));
        std::vector<uint8_t> reply(kMaxFrameBytes);
        reply.resize(core.next_reply(reply.data(), reply.size()));
        FrameParser p;
        std::vector<std::vector<uint8_t>> payloads;
        const auto frames = parse_all(p, reply, &payloads);
        EXPECT_EQ(frames.size(), 1u);
        EXPECT_TRUE(!frames.empty() && frames[0].type == MessageType::handshake &&
                    decode(payloads[0].data(), payloads[0].size(), handshake));
    }
    void send(const std::vector<uint8_t>& bytes) { core.receive(bytes.data(), bytes.size(), now_us); }
    void command(float t0, float t1, float t2, bool enable = true) {
        send(message_frame(MessageType::command, Command{enable, 3, {t0, t1, t2}}, ++sequence));
    }
    void setpoints(float t0, float t1, float t2) {
        send(message_frame(MessageType::command, Command{true, 3, {t0, t1, t2}, true}, ++sequence));
    }
    void tick(uint32_t us = 1000, const float* measured_n = nullptr) {
        now_us += us;
        core.control(now_us, measured_n, torque);
    }
};

// The tension loop of the three-wire device (the host's gains and coefficients) in float, with
// the limits of three_wire().
haptics::WireDeviceConfig three_wire_config() {
    haptics::WireDeviceConfig c = haptics::default_device_config("three-wire");
    c.tension_min_n = 0.25;
    c.tension_max_n = 20.0;
    c.drum_radius_mm = 6.0;
    c.motor.torque_limit_nm = 0.15;
    return c;
}
TensionLoopParams<float> three_wire_loop() { return convert<float>(haptics::tension_loop_params(three_wire_config())); }

// A device that closes its tension loop says so, takes set-points, and computes from them and
// its readings the torques the host's TensionController (double) computes from the same.
TEST(DeviceCore, ItsOwnTensionLoopComputesWhatTheHostsControllerDoes) {
    const TensionLoopParams<float> loop = three_wire_loop();
    Session s(&loop);
    EXPECT_TRUE(s.handshake.closes_tension_loop);
    haptics::TensionController host(three_wire_config());
    haptics::PerWire setpoint{}, measured{}, torque{}, used{};
    float measured_f[kMaxWires] = {};
    double largest_gap = 0.0;
    float largest_sent = 0.0f;
    for (int k = 0; k < 400; ++k) {
        for (int w = 0; w < 3; ++w) {
            setpoint[w] = static_cast<float>(1.0 + w + 0.8 * std::sin(0.03 * k + w));
            // The wire follows the last torque with a lag, plus a ripple the loop must answer.
            measured_f[w] = static_cast<float>(0.9 * measured[w] + 0.1 * torque[w] / 6e-3 + 0.05 * std::sin(0.7 * k));
            measured[w] = measured_f[w];
        }
        s.setpoints(static_cast<float>(setpoint[0]), static_cast<float>(setpoint[1]), static_cast<float>(setpoint[2]));
        for (int w = 0; w < 3; ++w) largest_sent = std::max(largest_sent, static_cast<float>(setpoint[w]));
        s.tick(1000, measured_f);
        host.update(setpoint, measured, torque, used);
        for (int w = 0; w < 3; ++w) largest_gap = std::max(largest_gap, std::fabs(s.torque[w] - torque[w]));
    }
    EXPECT_LT(largest_gap, 2e-6) << "N·m: float against double";
    EXPECT_GT(std::fabs(torque[2]), 0.005) << "the loop did drive the motor";
    EXPECT_FLOAT_EQ(s.core.largest_commanded_tension_n(), largest_sent);
}

// Set-points are held within [t_min, t_max] (a non-finite one: t_min), so no torque leaves the
// limits; a device without its own loop refuses them.
TEST(DeviceCore, TensionSetPointsAreHeldWithinItsLimitsAndRefusedWithoutALoop) {
    const TensionLoopParams<float> loop = three_wire_loop();
    Session s(&loop);
    const float measured[kMaxWires] = {0.3f, 0.3f, 0.3f};
    for (int k = 0; k < 300; ++k) {
        s.setpoints(1e6f, -5.0f, NAN);
        s.tick(1000, measured);
        for (int w = 0; w < 3; ++w) ASSERT_LE(std::fabs(s.torque[w]), 0.15f);
    }
    EXPECT_TRUE(s.core.status() & kCommandClamped);
    EXPECT_FLOAT_EQ(s.core.largest_commanded_tension_n(), 1e6f);
    EXPECT_FLOAT_EQ(s.torque[0], 0.15f) << "20 N asked of a wire reading 0.3 N: the torque limit";
    EXPECT_LT(s.torque[1], 0.25f * 6e-3f + 1e-3f) << "-5 N: held at t_min";
    Session plain;
    EXPECT_FALSE(plain.handshake.closes_tension_loop);
    plain.setpoints(1.0f, 1.0f, 1.0f);
    EXPECT_EQ(plain.core.commands(), 0u);
    EXPECT_EQ(plain.core.rejected_messages(), 1u);
}

TEST(DeviceCore, AppliesCommandsClampedToItsOwnLimits) {
    Session s;
    s.command(0.05f, 1e6f, -0.5f);
    s.tick();
    EXPECT_TRUE(s.core.commanded());
    EXPECT_FLOAT_EQ(s.torque[0], 0.05f);
    EXPECT_FLOAT_EQ(s.torque[1], 0.15f);
    EXPECT_FLOAT_EQ(s.torque[2], -0.15f);
    EXPECT_TRUE(s.core.status() & kCommandClamped);
    EXPECT_FLOAT_EQ(s.core.largest_commanded_torque_nm(), 1e6f);
    EXPECT_FLOAT_EQ(s.core.largest_applied_torque_nm(), 0.15f);
    s.command(NAN, INFINITY, 0.01f);
    s.tick();
    EXPECT_FLOAT_EQ(s.torque[0], s.core.holding_torque_nm()) << "non-finite: the holding torque";
    EXPECT_FLOAT_EQ(s.torque[1], s.core.holding_torque_nm());
    EXPECT_FLOAT_EQ(s.torque[2], 0.01f);
    EXPECT_FLOAT_EQ(s.core.holding_torque_nm(), 0.25f * 6e-3f);
}

TEST(DeviceCore, TheWatchdogRampsToTheHoldingTorqueNeverPastItAndWaitsForAHello) {
    Session s;
    s.command(0.12f, 0.0f, 0.12f);
    s.tick();
    EXPECT_FLOAT_EQ(s.torque[0], 0.12f);
    for (int k = 0; k < 20; ++k) s.tick();  // 21 ms without a command
    EXPECT_TRUE(s.core.status() & kWatchdogTripped);
    EXPECT_EQ(s.core.watchdog_trips(), 1u);
    const float hold = s.core.holding_torque_nm();
    float previous0 = s.torque[0], previous1 = s.torque[1];
    for (int k = 0; k < 100; ++k) {
        s.tick();
        EXPECT_LE(s.torque[0], previous0) << "wire 1 comes down";
        EXPECT_GE(s.torque[0], hold) << "never past the holding torque";
        EXPECT_GE(s.torque[1], previous1) << "wire 2 comes up";
        EXPECT_LE(s.torque[1], hold);
        previous0 = s.torque[0];
        previous1 = s.torque[1];
    }
    EXPECT_FLOAT_EQ(s.torque[0], hold) << "held after the 50 ms ramp";
    EXPECT_FLOAT_EQ(s.torque[1], hold);
    // A fault said so; commands are refused until a new hello.
    std::vector<uint8_t> reply(kMaxFrameBytes);
    reply.resize(s.core.next_reply(reply.data(), reply.size()));
    FrameParser p;
    std::vector<std::vector<uint8_t>> payloads;
    ASSERT_EQ(parse_all(p, reply, &payloads).size(), 1u);
    Fault f;
    ASSERT_TRUE(decode(payloads[0].data(), payloads[0].size(), f));
    EXPECT_EQ(f.code, FaultCode::watchdog);
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    EXPECT_FLOAT_EQ(s.torque[0], hold);
    s.send(message_frame(MessageType::hello, Hello{}));
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    EXPECT_FLOAT_EQ(s.torque[0], 0.1f) << "a new session";
}

// A failing host's last disable is a frame made beforehand with the fixed sequence number 0xFFFF
// (docs/device-protocol.md): the device takes it whatever the numbers before it, and holds.
// And the device core never sets a flag the host takes for a fault: its own are defined, and
// none says the hardware is unsafe (that is the firmware's, kOverCurrent in extra_status).
TEST(DeviceCore, TakesADisableWhateverItsSequenceNumberAndSetsNoFaultFlagOfItsOwn) {
    Session s;
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    EXPECT_TRUE(s.core.driven());
    s.send(message_frame(MessageType::command, Command{false, 3, {}}, 0xFFFF));
    s.tick();
    EXPECT_FALSE(s.core.driven()) << "the disable was taken";
    EXPECT_EQ(s.core.commands(), 2u);
    const auto own_flags_are_safe = [](uint16_t status) {
        return (status & ~kDefinedStatusFlags) == 0 && (status & kUnsafeHardwareFlags) == 0;
    };
    EXPECT_TRUE(own_flags_are_safe(s.core.status()));
    s.command(1e6f, 0.1f, 0.1f);  // clamped
    s.tick();
    EXPECT_TRUE(s.core.status() & kCommandClamped);
    EXPECT_TRUE(own_flags_are_safe(s.core.status()));
    for (int k = 0; k < 25; ++k) s.tick();  // the watchdog
    EXPECT_TRUE(s.core.status() & kWatchdogTripped);
    EXPECT_TRUE(own_flags_are_safe(s.core.status()));
    s.core.emergency_stop();
    EXPECT_TRUE(s.core.status() & kEmergencyStop);
    EXPECT_TRUE(own_flags_are_safe(s.core.status()));
}

TEST(DeviceCore, EmergencyStopZeroesEveryTorqueAtOnceAndLatches) {
    Session s;
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    s.core.emergency_stop();
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    for (int w = 0; w < 3; ++w) EXPECT_EQ(s.torque[w], 0.0f);
    EXPECT_TRUE(s.core.status() & kEmergencyStop);
    s.core.release_emergency_stop();
    s.command(0.1f, 0.1f, 0.1f);
    s.tick();
    EXPECT_FLOAT_EQ(s.torque[0], 0.1f);
}

TEST(DeviceCore, RefusesCommandsOutsideASessionOrForAnotherDevice) {
    DeviceCore core(three_wire());
    float torque[kMaxWires];
    const auto c = message_frame(MessageType::command, Command{true, 3, {0.1f, 0.1f, 0.1f}});
    core.receive(c.data(), c.size(), 0);
    core.control(1000, nullptr, torque);
    EXPECT_FALSE(core.commanded());
    EXPECT_LE(torque[0], core.holding_torque_nm());
    EXPECT_EQ(core.commands(), 0u);
    Session s;
    s.send(message_frame(MessageType::command, Command{true, 4, {0.1f, 0.1f, 0.1f, 0.1f}}));
    EXPECT_EQ(s.core.commands(), 0u);
    EXPECT_EQ(s.core.rejected_messages(), 1u);
    // A hello of another protocol version is answered (the host learns the device's) but starts nothing.
    DeviceCore other(three_wire());
    const auto hello = message_frame(MessageType::hello, Hello{2});
    other.receive(hello.data(), hello.size(), 0);
    other.receive(c.data(), c.size(), 0);
    EXPECT_EQ(other.commands(), 0u);
    std::vector<uint8_t> replies(2 * kMaxFrameBytes);
    size_t n = other.next_reply(replies.data(), kMaxFrameBytes);
    n += other.next_reply(replies.data() + n, kMaxFrameBytes);
    replies.resize(n);
    FrameParser p;
    std::vector<std::vector<uint8_t>> payloads;
    const auto frames = parse_all(p, replies, &payloads);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0].type, MessageType::handshake);
    EXPECT_EQ(frames[1].type, MessageType::fault);
    Fault f;
    ASSERT_TRUE(decode(payloads[1].data(), payloads[1].size(), f));
    EXPECT_EQ(f.code, FaultCode::version);
}

// Whatever arrives — valid commands with any float, corrupted frames, random bytes — no applied
// torque leaves [−torque_max, torque_max], and none is non-finite.
TEST(DeviceCore, NoInputMakesItApplyATorqueOutsideItsLimits) {
    Session s;
    std::mt19937 random(12345);
    std::uniform_real_distribution<float> any(-1e9f, 1e9f);
    const float specials[] = {NAN, INFINITY, -INFINITY, 1e38f, -1e38f, 0.1499f, 0.1501f};
    for (int k = 0; k < 20000; ++k) {
        const int kind = static_cast<int>(random() % 4);
        if (kind == 0) {
            s.command(any(random), specials[random() % 7], any(random) * 1e-9f, random() % 2 == 0);
        } else if (kind == 1) {
            auto f = message_frame(MessageType::command, Command{true, 3, {any(random), any(random), any(random)}});
            f[random() % f.size()] ^= static_cast<uint8_t>(1 + random() % 255);
            s.send(f);
        } else if (kind == 2) {
            std::vector<uint8_t> noise(random() % 40);
            for (auto& b : noise) b = static_cast<uint8_t>(random());
            s.send(noise);
        } else if (random() % 500 == 0) {
            s.send(message_frame(MessageType::hello, Hello{}));
        }
        s.tick(static_cast<uint32_t>(random() % 3000));
        for (int w = 0; w < 3; ++w) {
            ASSERT_TRUE(std::isfinite(s.torque[w]));
            ASSERT_LE(std::fabs(s.torque[w]), 0.15f);
        }
    }
    EXPECT_LE(s.core.largest_applied_torque_nm(), 0.15f);
    EXPECT_GT(s.core.largest_commanded_torque_nm(), 0.15f) << "commands beyond the limit did come";
    EXPECT_GT(s.core.parser().crc_errors(), 0u);
}

}  // namespace
}  // namespace videt::device_core
