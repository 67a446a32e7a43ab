// The device registry (haptics/device_registry.hpp): open_device gives the built-in devices (the
// one list of their names), device files, serial lines with and without a baud rate and any kind
// registered from outside the library — here a scripted fake device registered from this file,
// which is what adding a device takes; a bad spec is one line naming the option and the spec; the
// checks run when a device is opened (a ringing device file parses and validates, and is refused
// at open); a device reports its own link metrics, which the pipeline asks for at the end of a
// run and writes with today's JSON keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/haptics/device/simulated_wire_device.hpp"
#include "videt/haptics/device_registry.hpp"
#include "videt/haptics/emulator/device_emulator.hpp"
#include "videt/pipeline/pipeline.hpp"
#include "videt/pipeline/source.hpp"

namespace videt::haptics {
namespace {

// What open_device(spec, options) threw; empty when it opened the device.
std::string open_error(const std::string& spec, const DeviceOpenOptions& options = {}) {
    try {
        open_device(spec, options);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::string write_file(const ScratchDir& dir, const std::string& name, const std::string& text) {
    const std::string path = dir.file(name);
    std::ofstream(path) << text;
    return path;
}

// A three-wire device file whose parameters are each in range but whose tension loop rings.
const char* kRingingDevice = R"({"base": "three-wire", "motor": {"rotor_inertia_kg_m2": 1e-7}, "cable": {"axial_stiffness_n": 1e4}})";

TEST(DeviceRegistry, TheBuiltInDevicesAreOneListAndOpenAsDescriptionsToSimulate) {
    const std::vector<std::string> expected = {"one-wire", "three-wire", "four-wire"};
    EXPECT_EQ(builtin_device_names(), expected);
    EXPECT_EQ(builtin_device_list(" or "), "one-wire, three-wire or four-wire");
    for (const std::string& name : builtin_device_names()) {
        SCOPED_TRACE(name);
        const OpenedDevice d = open_device(name);
        EXPECT_EQ(d.config.name, name);
        EXPECT_EQ(d.hardware, nullptr) << "a built-in device is simulated";
        EXPECT_TRUE(is_builtin_device(name));
        EXPECT_FALSE(names_real_device(name));
        EXPECT_EQ(device_file(name), "");
        EXPECT_EQ(builtin_device_with_wires(d.config.wire_count), name);
    }
    EXPECT_EQ(builtin_device_with_wires(2), "");
    EXPECT_FALSE(is_builtin_device("two-wire"));
}

TEST(DeviceRegistry, AFileIsOpenedAsItsDescription) {
    const ScratchDir dir;
    const std::string path =
        write_file(dir, "spidar.json", R"({"base": "four-wire", "name": "lab spidar", "pid": {"kp": 0.7}})");
    const OpenedDevice d = open_device(path);
    EXPECT_EQ(d.config.name, "lab spidar");
    EXPECT_EQ(d.config.wire_count, 4);
    EXPECT_DOUBLE_EQ(d.config.pid.kp, 0.7);
    EXPECT_EQ(d.hardware, nullptr);
    EXPECT_EQ(device_file(path), path);
    EXPECT_FALSE(names_real_device(path));
}

TEST(DeviceRegistry, BadSpecsAreOneLineNamingTheOptionAndTheSpec) {
    const ScratchDir dir;
    DeviceOpenOptions o;
    o.option = "--haptic-device";
    struct Case {
        std::string spec, message;
    };
    const std::string missing = dir.file("nowhere.json");
    const Case cases[] = {
        {missing, "--haptic-device: '" + missing + "' is neither one-wire, three-wire, four-wire nor a readable device file"},
        {"serial:", "--haptic-device serial:: no serial line named (serial:PATH[,baud=N])"},
        {"serial:/dev/null,baud=fast", "--haptic-device serial:/dev/null,baud=fast: baud 'fast' is not a whole number of bit/s"},
        {"serial:/dev/null,baud=", "--haptic-device serial:/dev/null,baud=: baud '' is not a whole number of bit/s"},
        {"serial:/dev/null,parity=even",
         "--haptic-device serial:/dev/null,parity=even: unknown setting 'parity=even' (serial:PATH[,baud=N])"},
        {"serial:/dev/null,baud=12345", "--haptic-device serial:/dev/null: baud 12345 is not a serial line speed (9600, "},
        {"serial:/dev/null", "--haptic-device serial:/dev/null: not a serial line (a tty)"},
        {"serial:" + missing, "--haptic-device serial:" + missing + ": cannot open: No such file or directory"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.spec);
        const std::string e = open_error(c.spec, o);
        EXPECT_EQ(e.rfind(c.message, 0), 0u) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    // A bad file names the file and the key (wire_device_config.cpp's reader).
    const std::string typo = write_file(dir, "typo.json", R"({"tension_mx_n": 3})");
    EXPECT_EQ(open_error(typo, o), typo + ": tension_mx_n: unknown key");
}

TEST(DeviceRegistry, ARingingDeviceParsesAndIsRefusedWhenOpened) {
    const ScratchDir dir;
    const std::string path = write_file(dir, "stiff.json", kRingingDevice);
    // Reading and validating the file is range checks only: each parameter is in range.
    const WireDeviceConfig parsed = load_device_config(path);
    EXPECT_NO_THROW(validate(parsed, path));
    // Opening it runs the tension loop, which rings.
    const std::string e = open_error(path);
    EXPECT_EQ(e.rfind(path + ": the tension loop is unstable on a ", 0), 0u) << e;
    EXPECT_NE(e.find("motor.rotor_inertia_kg_m2 1e-07"), std::string::npos) << e;
    EXPECT_THROW(check_device(parsed, path), Error);
    EXPECT_NO_THROW(check_device(default_device_config("three-wire"), "three-wire"));
}

// --- a device registered from outside the library: one file, one registration ----------------

// Link metrics with every field set apart: frames as given, then 2, 3, 4, 5.5 ms, 6, 7, 0.25 and
// 0.75 ms in the order of DeviceLinkMetrics.
DeviceLinkMetrics numbered_link_metrics(std::int64_t frames) {
    DeviceLinkMetrics m;
    m.frames_received = frames;
    m.crc_errors = 2;
    m.missed_states = 3;
    m.stale_reads = 4;
    m.longest_gap_ms = 5.5;
    m.session_restarts = 6;
    m.rejected_readings = 7;
    m.round_trip_ms_p50 = 0.25;
    m.round_trip_ms_p99 = 0.75;
    return m;
}

// A scripted device: a real kind whose "hardware" holds the thimble at the device's home (the
// wire lengths to it, every tension at its minimum) and counts what the host wrote; its link
// reports fixed numbers.
class ScriptedDevice final : public WireDevice {
public:
    explicit ScriptedDevice(WireDeviceConfig config) : config_(std::move(config)) {}
    const WireDeviceConfig& config() const override { return config_; }
    void read(DeviceReadings& out) override {
        out.time_s = 0.001 * static_cast<double>(reads_.fetch_add(1) + 1);
        for (int w = 0; w < config_.wire_count; ++w) {
            out.length_mm[w] = (config_.anchors_mm[w] - config_.home_mm).norm();
            out.tension_n[w] = config_.tension_min_n;
        }
    }
    void write_torques(std::span<const double>) override { ++writes_; }
    std::optional<DeviceLinkMetrics> link_metrics() const override { return numbered_link_metrics(reads_.load()); }
    std::int64_t writes() const { return writes_.load(); }

private:
    WireDeviceConfig config_;
    std::atomic<std::int64_t> reads_{0}, writes_{0};
};

// "scripted:BASE": the scripted device on the built-in device BASE; "scripted:ringing" on a
// description whose tension loop rings.
OpenedDevice open_scripted(const std::string& argument, const DeviceOpenOptions& options) {
    WireDeviceConfig c;
    if (argument == "ringing") {
        c = default_device_config("three-wire");
        c.motor.rotor_inertia_kg_m2 = 1e-7;
        c.cable.axial_stiffness_n = 1e4;
    } else {
        c = default_device_config(argument, options.option + " scripted:" + argument);
    }
    c.name = "scripted " + argument;
    OpenedDevice d;
    d.config = c;
    d.hardware = std::make_unique<ScriptedDevice>(c);
    return d;
}

TEST(DeviceRegistry, ARegisteredKindIsOpenedAndChecked) {
    register_device_opener("scripted", open_scripted);
    const OpenedDevice d = open_device("scripted:four-wire");
    ASSERT_NE(d.hardware, nullptr);
    EXPECT_EQ(d.config.name, "scripted four-wire");
    EXPECT_EQ(d.hardware->wire_count(), 4);
    EXPECT_TRUE(names_real_device("scripted:four-wire"));
    EXPECT_EQ(device_file("scripted:four-wire"), "");
    // Its checks run at open, naming the spec.
    const std::string e = open_error("scripted:ringing");
    EXPECT_EQ(e.rfind("--device scripted:ringing: the tension loop is unstable on a ", 0), 0u) << e;
    // Its own errors are its own.
    EXPECT_EQ(open_error("scripted:two-wire"),
              "--device scripted:two-wire: unknown device 'two-wire' (one-wire, three-wire, four-wire or a JSON device file)");
    // A command that simulates its device reads a real kind's spec as a file name.
    DeviceOpenOptions simulated_only;
    simulated_only.allow_real = false;
    EXPECT_EQ(device_file("scripted:four-wire", false), "scripted:four-wire");
    EXPECT_EQ(open_error("scripted:four-wire", simulated_only),
              "--device: 'scripted:four-wire' is neither one-wire, three-wire, four-wire nor a readable device file");
}

TEST(DeviceRegistry, ASimulatedKindServesTheCommandsThatSimulate) {
    register_device_opener(
        "lab",
        [](const std::string& argument, const DeviceOpenOptions&) {
            OpenedDevice d;
            d.config = default_device_config("three-wire");
            d.config.name = "lab " + argument;
            d.config.tension_min_n = 0.3;
            return d;
        },
        /*real=*/false);
    DeviceOpenOptions simulated_only;
    simulated_only.allow_real = false;
    const OpenedDevice d = open_device("lab:bench-2", simulated_only);
    EXPECT_EQ(d.config.name, "lab bench-2");
    EXPECT_DOUBLE_EQ(d.config.tension_min_n, 0.3);
    EXPECT_EQ(d.hardware, nullptr);
    EXPECT_FALSE(names_real_device("lab:bench-2"));
    // A simulated kind that returns a driver is refused.
    register_device_opener(
        "liar", [](const std::string&, const DeviceOpenOptions&) { return open_scripted("three-wire", {}); }, false);
    EXPECT_EQ(open_error("liar:x"), "--device liar:x: a kind registered as simulated returned a driver");
}

// --- serial lines, through the device emulator on a pseudo-terminal -------------------------

class EmulatedLine {
public:
    explicit EmulatedLine(const ScratchDir& dir) {
        DeviceEmulatorOptions o;
        o.link_path = dir.file("dev");
        o.device = default_device_config("three-wire");
        o.realtime_priority = false;
        emulator_ = std::make_unique<DeviceEmulator>(o, ExplorationPath::line({20.0, 40.0}, {140.0, 40.0}));
        thread_ = std::thread([this] { emulator_->run(stop_, 0.0); });
        link_ = o.link_path;
    }
    ~EmulatedLine() {
        stop_ = true;
        thread_.join();
    }
    const std::string& link() const { return link_; }

private:
    std::unique_ptr<DeviceEmulator> emulator_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    std::string link_;
};

// Waits (at most 5 s) until the device's link has received a frame after the handshake.
std::optional<DeviceLinkMetrics> first_frames(const WireDevice& device) {
    std::optional<DeviceLinkMetrics> m = device.link_metrics();
    for (int i = 0; i < 5000 && m && m->frames_received == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        m = device.link_metrics();
    }
    return m;
}

TEST(DeviceRegistry, SerialSpecsWithAndWithoutABaudRate) {
    const ScratchDir dir;
    const EmulatedLine line(dir);
    DeviceOpenOptions o;
    o.lost_after_s = 0.5;  // a loaded machine may hold a thread that long
    for (const std::string& spec : {"serial:" + line.link(), "serial:" + line.link() + ",baud=115200"}) {
        SCOPED_TRACE(spec);
        EXPECT_TRUE(names_real_device(spec));
        EXPECT_EQ(device_file(spec), "");
        const OpenedDevice d = open_device(spec, o);
        ASSERT_NE(d.hardware, nullptr);
        EXPECT_EQ(d.config.name, "serial:" + line.link());
        EXPECT_EQ(d.config.wire_count, 3);
        const std::optional<DeviceLinkMetrics> m = first_frames(*d.hardware);
        ASSERT_TRUE(m.has_value()) << "a serial device has a link";
        EXPECT_GT(m->frames_received, 0);
    }
    // With a device file whose loop rings: refused at open, naming the file.
    const std::string stiff = write_file(dir, "stiff.json", kRingingDevice);
    o.config_file = stiff;
    const std::string e = open_error("serial:" + line.link(), o);
    EXPECT_EQ(e.rfind(stiff + ": the tension loop is unstable on a ", 0), 0u) << e;
}

// --- the device's link metrics --------------------------------------------------------------

TEST(DeviceLinkMetrics, WritesTodaysKeys) {
    const DeviceLinkMetrics m = numbered_link_metrics(1);
    nlohmann::json j = {{"seconds", 1.0}};
    m.write_json(j);
    const nlohmann::json expected = {
        {"seconds", 1.0},
        {"device_frames_received", 1},
        {"device_crc_errors", 2},
        {"device_missed_states", 3},
        {"device_stale_reads", 4},
        {"device_longest_gap_ms", 5.5},
        {"device_session_restarts", 6},
        {"device_rejected_readings", 7},
        {"device_round_trip_ms_p50", 0.25},
        {"device_round_trip_ms_p99", 0.75},
    };
    EXPECT_EQ(j, expected);
    EXPECT_FALSE(SimulatedWireDevice(default_device_config("three-wire"), 1).link_metrics().has_value())
        << "a simulated device has no link";
}

// The pipeline asks the device for its link's part at the end of a run; a run without a real
// device has none, and its JSON no device_* key.
TEST(DeviceLinkMetrics, ThePipelineAsksTheDeviceAtTheEndOfARun) {
    register_device_opener("scripted", open_scripted);
    const OpenedDevice d = open_device("scripted:three-wire");
    pipeline::SourceOptions so;
    so.width = 160;
    so.height = 120;
    so.max_disparity = 15;
    const std::unique_ptr<pipeline::StereoSource> source = pipeline::open_source("synthetic:person", so);
    pipeline::PipelineSettings po;
    pipeline::PipelineAttachments attached;
    po.seconds = 0.2;
    po.stereo.max_disparity = 15;
    po.device = d.config;
    attached.hardware = d.hardware.get();
    po.pin_threads = false;
    po.realtime_priority = false;
    po.haptic_spin_s = 0.0;
    const pipeline::PipelineResult r = pipeline::run_pipeline(*source, po, attached);
    ASSERT_EQ(r.metrics.end_reason, "time") << r.metrics.error;
    ASSERT_TRUE(r.metrics.device_link.has_value());
    const auto& scripted = static_cast<const ScriptedDevice&>(*d.hardware);
    EXPECT_GT(scripted.writes(), 0);
    EXPECT_EQ(r.metrics.device_link->frames_received, d.hardware->link_metrics()->frames_received)
        << "asked once the haptic loop had stopped";
    EXPECT_EQ(r.metrics.device_link->rejected_readings, 7);
    const nlohmann::json j = nlohmann::json::parse(r.metrics.to_json());
    EXPECT_EQ(j["device_missed_states"], 3);
    EXPECT_EQ(j["device_round_trip_ms_p99"], 0.75);

    po.clock = pipeline::ClockMode::simulated;
    const std::unique_ptr<pipeline::StereoSource> again = pipeline::open_source("synthetic:person", so);
    const pipeline::PipelineResult sim = pipeline::run_pipeline(*again, po);
    EXPECT_FALSE(sim.metrics.device_link.has_value());
    const nlohmann::json keys = nlohmann::json::parse(sim.metrics.to_json());
    for (const auto& [key, value] : keys.items()) EXPECT_NE(key.rfind("device_", 0), 0u) << key;
}

}  // namespace
}  // namespace videt::haptics
