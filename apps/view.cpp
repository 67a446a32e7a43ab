// `videt view`: a recording (`videt run --record`, `videt demo`) or an exploration trace with its
// model (`videt explore`) played back in the live viewer, with a timeline to scrub
// (docs/viewer.md). Runs until interrupted, or for --seconds.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "videt/error.hpp"
#include "videt/viewer/replay.hpp"

namespace videt::cli {
namespace {

struct ViewOptions {
    std::string input;
    std::string model;
    std::string device;
    std::string serve = "127.0.0.1:0";
    double seconds = 0.0;
};

int run_view(const ViewOptions& o) {
    if (!(o.seconds >= 0.0 && o.seconds <= 86400.0)) throw Error("--seconds: must be in [0, 86400] (0: until interrupted)");
    const viewer::Recording recording = viewer::Recording::load(o.input, o.model, o.device);
    viewer::LiveViewerOptions vo;
    vo.server.listen = o.serve;
    vo.replay = true;
    vo.steered_recorded = recording.steered_recorded;
    if (!recording.steered_recorded)
        std::fprintf(stderr,
                     "videt view: %s: the trace has no steered column (recorded before it existed): who had the finger "
                     "is not known, shown as not recorded\n",
                     o.input.c_str());
    viewer::LiveViewer live(vo, nullptr);
    std::fprintf(stderr, "videt view: viewer at %s (%s: %zu frames, %.1f s; Ctrl-C ends)\n", live.url().c_str(),
                 o.input.c_str(), recording.model ? std::size_t{1} : recording.frames.size(), recording.duration_s);
    if (const std::string warning = live.reach_warning(); !warning.empty())
        std::fprintf(stderr, "videt view: %s\n", warning.c_str());
    std::fflush(stderr);
    const StopSignals stop;
    viewer::play_recording(recording, live, stop.flag(), o.seconds);
    return stop.stopped() ? kInterruptedExit : 0;
}

}  // namespace

void add_view_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<ViewOptions>();
    CLI::App* cmd = app.add_subcommand("view", "Play a recording (or an exploration trace) back in the live viewer");
    cmd->add_option("recording", o->input, "A folder from videt run --record or videt demo, or a trace CSV from videt explore")
        ->required();
    cmd->add_option("--model", o->model, "With a trace CSV: the relief it explored (PLY, OBJ or GLB model, or disparity map)");
    cmd->add_option("--device", o->device, "The device (a built-in name or JSON file; default: by the trace's wire count)");
    cmd->add_option("--serve", o->serve, "[ADDR:]PORT to serve at (ADDR defaults to 127.0.0.1; port 0: any free port)")
        ->capture_default_str();
    cmd->add_option("--seconds", o->seconds, "Serve this long, s (0: until interrupted)")->capture_default_str();
    cmd->callback([o, &action] { action = [o] { return run_view(*o); }; });
}

}  // namespace videt::cli
