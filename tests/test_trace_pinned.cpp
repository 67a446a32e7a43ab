// The exploration traces are pinned: `videt explore` (simulated time) and `videt run --simulated`
// write, for a seed and options, the same bytes every time (FNV-1a 64 checksums on these exact
// commands). History of the pins: first taken from the code before the haptic session was
// shared by explore and the pipeline, which then wrote the same bytes; updated once when the
// safety_hold column was added at the end of every row (the rows with that column removed are
// still those bytes). A change that alters the haptic behaviour on purpose updates the checksums
// and says why here. The simulated run's pin was updated when the matching cost became truncated
// (StereoParams::cost_truncation): its relief, and so its trace, comes from the matcher. All four
// pins were updated when the steered column was added at the end of every row (who had the
// finger: a page of the live viewer or the virtual user): the rows with that column removed are
// still the bytes of the pins before, and in these runs, where no page steers, the column is 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/haptics/user/steering.hpp"
#include "videt/pipeline/pipeline.hpp"
#include "videt/pipeline/source.hpp"

namespace {

using videt::test::data_path;
using videt::test::read_text;
using videt::test::run_cli;

std::uint64_t fnv1a64(const std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

TEST(PinnedTrace, ExploreWritesTheSameTraceAsBefore) {
    const ScratchDir dir;
    const struct {
        const char* device;
        std::uint64_t fnv;
    } cases[] = {{"one-wire", 0x6b6f894528a1becdull}, {"three-wire", 0x89b7fa491824e78cull}, {"four-wire", 0x1bc172866b281cd6ull}};
    for (const auto& c : cases) {
        SCOPED_TRACE(c.device);
        const std::string trace = dir.file(std::string(c.device) + ".csv");
        const auto r = run_cli("explore " + data_path("stereo/teddy/gt.png") + " --disparity-scale 4 --device " + c.device +
                                   " --path raster --seconds 1.5 --seed 3 --trace " + trace,
                               dir.path());
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string text = read_text(trace);
        EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1501);
        EXPECT_EQ(fnv1a64(text), c.fnv) << std::hex << fnv1a64(text);
    }
}

TEST(PinnedTrace, SimulatedRunWritesTheSameTraceAsBefore) {
    const ScratchDir dir;
    const auto r = run_cli("run --source synthetic:person --simulated --seconds 3 --record " + dir.file("rec"), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string text = read_text(dir.path() / "rec" / "trace.csv");
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3001);
    EXPECT_EQ(fnv1a64(text), 0x963207c53cf1eb14ull) << std::hex << fnv1a64(text);
}

// The steered column, last in every row, is 1 at each tick a page has the finger (the pipeline's
// SteeringInput, as the live viewer drives it) and 0 otherwise: a simulated run steered from its
// first tick records 1 on every row, the same run unsteered 0 on every row.
TEST(TraceSteeredColumn, RecordsEachTickWhetherAPageHadTheFinger) {
    const ScratchDir dir;
    const auto last_column = [&](bool steer) {
        videt::pipeline::SourceOptions so;
        const auto source = videt::pipeline::open_source("synthetic:person", so);
        videt::pipeline::PipelineOptions o;
        o.clock = videt::pipeline::ClockMode::simulated;
        o.seconds = 0.5;
        o.record_dir = dir.file(steer ? "steered" : "unsteered");
        o.record_every = 0;
        o.device = videt::haptics::default_device_config("three-wire");
        videt::haptics::SteeringInput steering;
        if (steer) steering.steer_to(90.0, 70.0);
        o.steering = &steering;
        const videt::pipeline::PipelineResult r = videt::pipeline::run_pipeline(*source, o);
        EXPECT_EQ(r.metrics.end_reason, "time") << r.metrics.error;
        std::ifstream in(o.record_dir + "/trace.csv");
        std::string line;
        std::getline(in, line);
        EXPECT_EQ(line.substr(line.rfind(',') + 1), "steered");
        long ones = 0, zeros = 0;
        while (std::getline(in, line)) {
            const std::string cell = line.substr(line.rfind(',') + 1);
            ones += cell == "1";
            zeros += cell == "0";
        }
        return std::pair{ones, zeros};
    };
    EXPECT_EQ(last_column(true), std::pair(500L, 0L));
    EXPECT_EQ(last_column(false), std::pair(0L, 500L));
}

}  // namespace
