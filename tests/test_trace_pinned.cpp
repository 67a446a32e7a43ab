// The exploration traces are pinned: `videt explore` (simulated time) and `videt run --simulated`
// write, for a seed and options, the same bytes every time (FNV-1a 64 checksums on these exact
// commands). History of the pins: first taken from the code before the haptic session was
// shared by explore and the pipeline, which then wrote the same bytes; updated once when the
// safety_hold column was added at the end of every row (the rows with that column removed are
// still those bytes). A change that alters the haptic behaviour on purpose updates the checksums
// and says why here. The simulated run's pin was updated when the matching cost became truncated
// (StereoParams::cost_truncation): its relief, and so its trace, comes from the matcher.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"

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
    } cases[] = {{"one-wire", 0x06837f359d912ab1ull}, {"three-wire", 0x3c091f7661b24b18ull}, {"four-wire", 0xd9d63d32d53c3b5aull}};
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
    EXPECT_EQ(fnv1a64(text), 0x83d52715700cb790ull) << std::hex << fnv1a64(text);
}

}  // namespace
