// `videt run` and `videt demo` from the outside: bad sources give one clear line and a non-zero
// exit with no recording; a source that ends stops cleanly with complete recordings; --json
// carries the metrics the issue names.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "scratch_dir.hpp"
#include "videt/image_io.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
    int code;
    std::string out, err;
};

Result run(const std::string& args) {
    const fs::path dir = fs::temp_directory_path();
    const std::string out = (dir / ("videt_run_out_" + std::to_string(::getpid()))).string();
    const std::string err = (dir / ("videt_run_err_" + std::to_string(::getpid()))).string();
    const int status = std::system((std::string(VIDET_CLI) + " " + args + " >" + out + " 2>" + err).c_str());
    auto slurp = [](const std::string& p) {
        std::ifstream in(p);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    fs::remove(out);
    fs::remove(err);
    return r;
}

int lines(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n';
    return n;
}

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("videt_runcli_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

videt::ImageU8 noise_image(int w, int h, int shift) {
    videt::ImageU8 im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint32_t v = static_cast<std::uint32_t>((x + shift) * 2654435761u ^ y * 40503u);
            v ^= v >> 13;
            im(x, y) = static_cast<std::uint8_t>(v * 2246822519u >> 24);
        }
    return im;
}

// The keys of the metrics JSON (`--json`, metrics.json) as they were before the metrics were
// split by part, recorded from `videt run --simulated --json` and `videt demo --json` of commit
// 00eb0eb (the same 62 keys for both, and these 11 more with --serve): every one is still there.
const char* const kRecordedKeys[] = {
    "after_relief_ms_max", "after_relief_ms_mean", "at_last_disparity_pixels", "bad_1px_share_mean", "clock",
    "contact_share", "dropped_frames", "end_reason", "frames", "frames_captured", "frames_scored", "haptic_cpu",
    "haptic_missed_ticks", "haptic_overruns_host", "haptic_overruns_over_1ms", "haptic_overruns_own",
    "haptic_period_max_dev_ms", "haptic_period_p99_dev_ms", "haptic_rate_hz", "haptic_realtime_priority",
    "haptic_tick_ms_max", "haptic_tick_ms_p99", "haptic_ticks", "height", "latency_ms_last", "latency_ms_max",
    "latency_ms_p50", "latency_ms_p95", "latency_samples", "matched_pixels", "max_commanded_force_n",
    "max_disparity", "max_force_n", "max_force_rate_n_per_s", "memory_locked", "relief_ms_max", "relief_ms_mean",
    "reliefs_unused", "rms_z_error_mm", "safety_trips", "saturated_frames", "seconds", "setpoint_max_n",
    "setpoint_min_n", "source", "source_ms_max", "source_ms_mean", "source_ms_p95", "stereo_fps", "stereo_ms_max",
    "stereo_ms_mean", "stereo_ms_p95", "stereo_threads", "tension_limits_n", "tension_max_n", "tension_mean_n",
    "tension_min_n", "trace_rows", "trace_rows_dropped", "true_tension_max_n", "true_tension_min_n", "width"};
const char* const kRecordedViewerKeys[] = {
    "viewer_api_errors", "viewer_bytes_sent", "viewer_clients_max", "viewer_control_accepted",
    "viewer_control_errors", "viewer_control_rejected", "viewer_encode_cpu_ms_mean", "viewer_encode_ms_mean",
    "viewer_frames_dropped", "viewer_frames_sent", "viewer_url"};

void expect_recorded_keys(const nlohmann::json& j, bool viewer, const std::string& what) {
    for (const char* key : kRecordedKeys) EXPECT_TRUE(j.contains(key)) << what << ": " << key;
    if (!viewer) return;
    for (const char* key : kRecordedViewerKeys) EXPECT_TRUE(j.contains(key)) << what << ": " << key;
}

}  // namespace

TEST(RunCli, MissingFilesGiveOneLineAndNoRecording) {
    const fs::path d = fresh_dir("missing");
    const Result r = run("run --source pairs:" + (d / "l_%03d.png").string() + "," + (d / "r_%03d.png").string() +
                         " --seconds 1 --record " + (d / "rec").string());
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("l_%03d.png"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "rec"));
    fs::remove_all(d);
}

TEST(RunCli, UnequalSizesNameTheFile) {
    const fs::path d = fresh_dir("sizes");
    videt::write_png((d / "l_0.png").string(), noise_image(64, 48, 0));
    videt::write_png((d / "r_0.png").string(), noise_image(60, 48, 0));
    const Result r = run("run --source pairs:" + (d / "l_%d.png").string() + "," + (d / "r_%d.png").string() +
                         " --seconds 1");
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("r_0.png"), std::string::npos) << r.err;
    fs::remove_all(d);
}

TEST(RunCli, ARecordingIntoASourceFolderIsRefusedBeforeItWrites) {
    // The source's files are declared from its parsed specification: --record onto one of its
    // folders is refused in one line, and nothing is written there.
    const fs::path d = fresh_dir("into_source");
    for (const char* side : {"L", "R"}) {
        fs::create_directories(d / side);
        for (int k = 0; k < 2; ++k)
            videt::write_png((d / side / ("f_" + std::to_string(k) + ".png")).string(), noise_image(160, 120, k));
    }
    const Result r = run("run --simulated --seconds 1 --max-disparity 31 --source pairs:" + (d / "L").string() + "," +
                         (d / "R").string() + " --record " + (d / "R").string());
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--record"), std::string::npos) << r.err;
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(d / "R")) ++entries;
    EXPECT_EQ(entries, 2) << "the source's folder was written to";
    fs::remove_all(d);
}

TEST(RunCli, ACameraThatIsNotThere) {
    const Result r = run("run --source camera:57 --seconds 1");
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("camera"), std::string::npos) << r.err;
}

TEST(RunCli, BadOptionsAreNamed) {
    Result r = run("run --source tv:1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("--source"), std::string::npos) << r.err;
    r = run("run --source synthetic:person --seconds -1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("--seconds"), std::string::npos) << r.err;
    r = run("run --source synthetic:person --device nowhere.json");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("nowhere.json"), std::string::npos) << r.err;
}

TEST(RunCli, ASequenceThatEndsStopsCleanlyWithCompleteRecordings) {
    const fs::path d = fresh_dir("ends");
    for (int k = 0; k < 4; ++k) {
        videt::write_png((d / ("l_" + std::to_string(k) + ".png")).string(), noise_image(160, 120, 10 + k));
        videt::write_png((d / ("r_" + std::to_string(k) + ".png")).string(), noise_image(160, 120, 0 + k));
    }
    const fs::path rec = d / "rec";
    const Result r = run("run --simulated --source pairs:" + (d / "l_%d.png").string() + "," +
                         (d / "r_%d.png").string() + " --max-disparity 31 --seconds 5 --json --record " + rec.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("ended after 4 frames"), std::string::npos) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["end_reason"], "source_ended");
    EXPECT_EQ(j["frames"], 4);
    // Every recorded file is whole: the disparity frames, the frame table, the trace, the metrics.
    for (int k = 0; k < 4; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.pfm", k);
        const videt::ImageF32 disparity = videt::read_pfm((rec / "disparity" / name).string());
        EXPECT_EQ(disparity.width(), 160);
    }
    // (whole_rows: the data rows, -2 if one has not the header's columns)
    EXPECT_EQ(videt::test::whole_rows((rec / "frames.csv").string()), 4);
    EXPECT_EQ(videt::test::read_text(rec / "trace.csv").rfind("t_s,x_mm,y_mm,z_mm,proxy_x_mm", 0), 0u);
    EXPECT_EQ(videt::test::whole_rows((rec / "trace.csv").string()), j["haptic_ticks"].get<long long>());
    std::ifstream metrics(rec / "metrics.json");
    EXPECT_EQ(nlohmann::json::parse(metrics)["frames"], 4);
    fs::remove_all(d);
}

TEST(RunCli, JsonCarriesTheNamedMetrics) {
    const Result r = run("run --source synthetic:person --simulated --seconds 0.3 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"stereo_fps", "frames", "dropped_frames", "latency_ms_p50", "latency_ms_p95",
                            "latency_ms_max", "haptic_rate_hz", "haptic_period_p99_dev_ms", "haptic_overruns_over_1ms"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["frames"], 9);  // 0.3 s at 30 fps
    EXPECT_LT(j["bad_1px_share_mean"].get<double>(), 0.05);
    expect_recorded_keys(j, false, "run --json");
    const Result served = run("run --source synthetic:person --simulated --seconds 0.3 --json --serve 127.0.0.1:0");
    ASSERT_EQ(served.code, 0) << served.err;
    expect_recorded_keys(nlohmann::json::parse(served.out), true, "run --json --serve");
}

TEST(RunCli, RealTimeRunAndDemoWriteTheirOutputs) {
    // A short real-time run: numbers are reported, not asserted (this machine is shared). Under a
    // sanitizer the first frame alone may take 1.5 s beside the other tests (measured under
    // ThreadSanitizer: "no relief was built"), so the run is longer there.
    const fs::path d = fresh_dir("demo");
    const Result r = run(std::string("demo --json --seconds ") + (VIDET_SANITIZED ? "6" : "1.5") + " --out " + d.string());
    ASSERT_EQ(r.code, 0) << r.err;
    expect_recorded_keys(nlohmann::json::parse(r.out), false, "demo --json");
    for (const char* f : {"left.png", "disparity.png", "relief.wrl", "relief.png", "trace.csv", "trace.svg", "metrics.json"})
        EXPECT_TRUE(fs::exists(d / f)) << f;
    std::ifstream metrics(d / "metrics.json");
    const nlohmann::json j = nlohmann::json::parse(metrics);
    expect_recorded_keys(j, false, "metrics.json");
    EXPECT_GT(j["frames"].get<int>(), 0);
    // The trace holds one whole row per haptic tick the metrics count (how many ticks 1.5 s gave
    // depends on the machine, and is not asserted).
    EXPECT_GT(j["haptic_ticks"].get<long long>(), 0);
    EXPECT_EQ(videt::test::whole_rows((d / "trace.csv").string()), j["trace_rows"].get<long long>());
    fs::remove_all(d);
}

// SIGINT (Ctrl-C) and SIGTERM during a recorded real-time run: once the recording holds frames,
// the signal ends the run with exit 130, and every file of the recording reads back whole: the
// frame table and the trace have the rows metrics.json counts, and each frame the table lists
// whose index is a multiple of the recording stride has its disparity PFM, of the scene's size,
// with no other file there.
class RunSignals : public ::testing::TestWithParam<int> {};

TEST_P(RunSignals, RecordingReadsBackFileByFile) {
    const ScratchDir dir;
    const fs::path rec = dir.path() / "rec";
    videt::test::Child child(dir.path(), {"run", "--source", "synthetic:person", "--seconds", "600", "--record-every",
                                          "3", "--record", rec.string()});
    ASSERT_TRUE(videt::test::wait_until(child, [&] { return videt::test::whole_rows((rec / "frames.csv").string()) >= 4; }))
        << child.err();
    child.signal(GetParam());
    ASSERT_EQ(child.wait(), 130) << child.err();
    EXPECT_NE(child.out().find("(interrupted)"), std::string::npos) << child.out();  // the summary says so
    const nlohmann::json j = nlohmann::json::parse(videt::test::read_text(rec / "metrics.json"));
    EXPECT_EQ(j["end_reason"], "interrupted");
    const long long frames = j["frames"].get<long long>();
    EXPECT_GE(frames, 4);
    EXPECT_EQ(videt::test::whole_rows((rec / "frames.csv").string()), frames);
    EXPECT_EQ(videt::test::whole_rows((rec / "trace.csv").string()), j["trace_rows"].get<long long>());
    EXPECT_GT(j["trace_rows"].get<long long>(), 0);
    // The frames listed, and the PFMs the stride asks for.
    std::ifstream table(rec / "frames.csv");
    std::string line;
    std::getline(table, line);
    std::set<std::string> expected;
    long long previous = -1;
    while (std::getline(table, line)) {
        // The source's frame index: rising, with gaps where the matcher was busy and the source
        // dropped frames (real time).
        const long long index = std::stoll(line.substr(0, line.find(',')));
        EXPECT_GT(index, previous);
        previous = index;
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06lld.pfm", index);
        if (index % 3 == 0) expected.insert(name);
    }
    std::set<std::string> found;
    for (const auto& entry : fs::directory_iterator(rec / "disparity")) {
        found.insert(entry.path().filename().string());
        const videt::ImageF32 disparity = videt::read_pfm(entry.path().string());  // whole, or this throws
        EXPECT_EQ(disparity.width(), j["width"].get<int>());
        EXPECT_EQ(disparity.height(), j["height"].get<int>());
    }
    EXPECT_EQ(found, expected);
}

INSTANTIATE_TEST_SUITE_P(RunCli, RunSignals, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) { return info.param == SIGINT ? "Sigint" : "Sigterm"; });

TEST(RunCli, SyntheticSceneSize) {
    Result r = run("run --source synthetic:person --synthetic-size 320x240 --max-disparity 31 --simulated --seconds 0.2 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["width"], 320);
    EXPECT_EQ(j["height"], 240);
    EXPECT_LT(j["bad_1px_share_mean"].get<double>(), 0.05);
    r = run("run --source synthetic:person --synthetic-size 320by240");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("--synthetic-size"), std::string::npos) << r.err;
}
