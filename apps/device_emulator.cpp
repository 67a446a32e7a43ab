// `videt device-emulator`: a wire device on a pseudo-terminal — the device core, the simulated
// motors, cables and sensors and the virtual user's finger, in real time on the device side of a
// serial line that `videt run --device serial:PATH` drives (docs/device-protocol.md). Fault
// options inject corrupt and dropped frames, latency, silence, an emergency stop and a lying
// handshake. On its end it prints what it saw and did (--json: as JSON).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "stop_signals.hpp"
#include "videt/error.hpp"
#include "videt/haptics/device_registry.hpp"
#include "videt/haptics/emulator/device_emulator.hpp"
#include "videt/pipeline/pipeline.hpp"

namespace videt::cli {
namespace {

struct EmulatorOptions {
    std::string link;
    std::string device = "three-wire";
    std::string path = "row:0.42";
    std::string synthetic_size = "640x480";
    int max_disparity = 63;
    std::uint32_t seed = 1;
    int corrupt_every = 0, drop_every = 0;
    double latency_us = 0.0;
    double stop_after_s = -1.0, estop_at_s = -1.0, over_current_at_s = -1.0;
    std::string handshake_fault = "none";
    double seconds = 0.0;
    bool json = false;
    bool no_realtime_priority = false;
};

nlohmann::json to_json(const haptics::EmulatorStatistics& s) {
    return {{"seconds", s.seconds},
            {"periods", s.periods},
            {"late_periods", s.late_periods},
            {"latest_period_ms", s.latest_period_ms},
            {"period_work_us_mean", s.period_work_us_mean},
            {"period_work_us_max", s.period_work_us_max},
            {"sessions", s.sessions},
            {"commands", s.commands},
            {"host_crc_errors", s.host_crc_errors},
            {"rejected_messages", s.rejected_messages},
            {"watchdog_trips", s.watchdog_trips},
            {"states_sent", s.states_sent},
            {"states_corrupted", s.states_corrupted},
            {"states_dropped", s.states_dropped},
            {"states_faulty_at_end", s.states_faulty_at_end},
            {"frames_not_written", s.frames_not_written},
            {"emergency_stop", s.emergency_stop},
            {"went_silent", s.went_silent},
            {"over_current", s.over_current},
            {"largest_commanded_torque_nm", s.largest_commanded_torque_nm},
            {"largest_applied_torque_nm", s.largest_applied_torque_nm},
            {"torque_limit_nm", s.torque_limit_nm},
            {"largest_commanded_tension_n", s.largest_commanded_tension_n},
            {"tension_min_n", s.tension_min_n},
            {"tension_max_n", s.tension_max_n},
            {"true_tension_min_n", s.true_tension_min_n},
            {"true_tension_max_n", s.true_tension_max_n}};
}

haptics::HandshakeFault handshake_fault(const std::string& name) {
    if (name == "none") return haptics::HandshakeFault::none;
    if (name == "zero-wires") return haptics::HandshakeFault::zero_wires;
    if (name == "tension-limits") return haptics::HandshakeFault::tension_limits;
    if (name == "nan-calibration") return haptics::HandshakeFault::nan_calibration;
    if (name == "far-anchor") return haptics::HandshakeFault::far_anchor;
    throw Error("--handshake-fault " + name + ": expected none, zero-wires, tension-limits, nan-calibration or far-anchor");
}

int emulate(const EmulatorOptions& o) {
    if (o.corrupt_every < 0) throw Error("--corrupt-every: must be >= 0 (0: none)");
    if (o.drop_every < 0) throw Error("--drop-every: must be >= 0 (0: none)");
    if (!(o.seconds >= 0.0 && o.seconds <= haptics::kMaxSessionSeconds))
        throw Error("--seconds: must be in [0, 86400] s (0: until interrupted)");
    if (!(o.latency_us >= 0.0 && o.latency_us <= haptics::kMaxEmulatorLatencyS * 1e6))
        throw Error("--latency-us: must be in [0, 100000] us");
    if (std::isnan(o.stop_after_s) || o.stop_after_s > haptics::kMaxSessionSeconds)
        throw Error("--stop-after: must be a number of seconds (< 0: never)");
    if (std::isnan(o.estop_at_s) || o.estop_at_s > haptics::kMaxSessionSeconds)
        throw Error("--estop-at: must be a number of seconds (< 0: never)");
    if (std::isnan(o.over_current_at_s) || o.over_current_at_s > haptics::kMaxSessionSeconds)
        throw Error("--over-current-at: must be a number of seconds (< 0: never)");
    // The virtual user's path over the relief of the host's source, as `videt run` lays it.
    pipeline::PipelineSettings po;
    haptics::DeviceOpenOptions device_options;
    device_options.allow_real = false;  // the device it emulates is simulated
    po.device = haptics::open_device(o.device, device_options).config;
    po.path = o.path;
    po.stereo.max_disparity = o.max_disparity;
    const auto [width, height] = parse_image_size(o.synthetic_size, "--synthetic-size");
    if (o.max_disparity < 1 || o.max_disparity >= width) throw Error("--max-disparity: must be in [1, image width)");
    const haptics::ExplorationPath path = pipeline::exploration_path(po, width, height);
    pipeline::check_exploration_path(po, path);

    haptics::DeviceEmulatorOptions eo;
    eo.link_path = o.link;
    eo.device = po.device;
    eo.user = po.user;
    eo.start_z_mm = po.relief.height_mm + pipeline::kStartAboveReliefMm;
    eo.seed = o.seed;
    eo.faults.corrupt_every = o.corrupt_every;
    eo.faults.drop_every = o.drop_every;
    eo.faults.latency_s = o.latency_us * 1e-6;
    eo.faults.silent_after_s = o.stop_after_s;
    eo.faults.estop_at_s = o.estop_at_s;
    eo.faults.over_current_at_s = o.over_current_at_s;
    eo.faults.handshake = handshake_fault(o.handshake_fault);
    eo.realtime_priority = !o.no_realtime_priority;
    haptics::DeviceEmulator emulator(eo, path);
    std::fprintf(stderr, "videt device-emulator: %s (%d wires) on %s, linked at %s\n", po.device.name.c_str(),
                 po.device.wire_count, emulator.terminal().c_str(), o.link.c_str());
    const StopSignals stop;
    emulator.run(*stop.flag(), o.seconds);
    const haptics::EmulatorStatistics s = emulator.statistics();
    if (o.json) {
        std::printf("%s\n", to_json(s).dump(2).c_str());
    } else {
        std::printf(
            "videt device-emulator: %.1f s, %lld periods (%lld late), %lld sessions, %lld commands\n"
            "  states: %lld sent, %lld corrupted, %lld dropped; %lld frames the line did not take\n"
            "  host frames: %lld CRC errors, %lld refused; %lld watchdog trips%s%s%s\n"
            "  torque: largest commanded %.4f N*m, largest applied %.4f N*m (limit %.4f); largest tension set-point "
            "%.3f N (limits %.3f..%.3f)\n",
            s.seconds, static_cast<long long>(s.periods), static_cast<long long>(s.late_periods),
            static_cast<long long>(s.sessions), static_cast<long long>(s.commands), static_cast<long long>(s.states_sent),
            static_cast<long long>(s.states_corrupted), static_cast<long long>(s.states_dropped),
            static_cast<long long>(s.frames_not_written), static_cast<long long>(s.host_crc_errors),
            static_cast<long long>(s.rejected_messages), static_cast<long long>(s.watchdog_trips),
            s.emergency_stop ? ", emergency stop" : "", s.went_silent ? ", went silent" : "",
            s.over_current ? ", over-current flagged" : "",
            s.largest_commanded_torque_nm, s.largest_applied_torque_nm, s.torque_limit_nm, s.largest_commanded_tension_n,
            s.tension_min_n, s.tension_max_n);
    }
    return stop.stopped() ? kInterruptedExit : 0;
}

// The built-in devices a serial line can carry (protocol 1 has no wire-direction sensor: 3 or
// more wires), as words.
std::string serial_builtin_devices() {
    std::string text;
    for (const std::string& name : haptics::builtin_device_names())
        if (haptics::default_device_config(name).wire_count >= 3) text += (text.empty() ? "" : ", ") + name;
    return text;
}

}  // namespace

void add_device_emulator_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<EmulatorOptions>();
    CLI::App* cmd = app.add_subcommand(
        "device-emulator", "Emulate a wire device on a pseudo-terminal for `videt run --device serial:PATH`");
    cmd->add_option("--link", o->link, "Make the device end of the line reachable at this path (a symbolic link)")
        ->required();
    cmd->add_option("--device", o->device, serial_builtin_devices() + " or a JSON device file")->capture_default_str();
    cmd->add_option("--path", o->path, "The virtual user's path: row:F, raster, line:X0,Y0,X1,Y1 (mm) or a file")
        ->capture_default_str();
    cmd->add_option("--synthetic-size", o->synthetic_size,
                    "The size of the host's source, WIDTHxHEIGHT: the path is laid over its relief")
        ->capture_default_str();
    cmd->add_option("--max-disparity", o->max_disparity, "The host's largest disparity, px (the relief's scale)")
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Sensor noise seed")->capture_default_str();
    cmd->add_option("--corrupt-every", o->corrupt_every, "Flip a bit in every N-th state frame (0: none)")
        ->capture_default_str();
    cmd->add_option("--drop-every", o->drop_every, "Leave out every N-th state frame (0: none)")->capture_default_str();
    cmd->add_option("--latency-us", o->latency_us, "Send every frame this much later, us")->capture_default_str();
    cmd->add_option("--stop-after", o->stop_after_s,
                    "Fall silent this long after the first hello, s (0: never answer; < 0: never)")
        ->capture_default_str();
    cmd->add_option("--estop-at", o->estop_at_s, "Press the emergency stop this long after the first hello, s (< 0: never)")
        ->capture_default_str();
    cmd->add_option("--over-current-at", o->over_current_at_s,
                    "Flag over-current in every state from this long after the first hello, s (< 0: never)")
        ->capture_default_str();
    cmd->add_option("--handshake-fault", o->handshake_fault,
                    "Send an impossible handshake: none, zero-wires, tension-limits, nan-calibration or far-anchor")
        ->capture_default_str();
    cmd->add_option("--seconds", o->seconds, "Run this long, s (0: until interrupted)")->capture_default_str();
    cmd->add_flag("--json", o->json, "Print what it saw and did as JSON at the end");
    cmd->add_flag("--no-realtime-priority", o->no_realtime_priority,
                  "Do not ask for SCHED_FIFO 85 on the last CPU nor lock the memory");
    cmd->callback([o, &action] { action = [o] { return emulate(*o); }; });
}

}  // namespace videt::cli
