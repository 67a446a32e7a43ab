// `videt eval` end to end: one map against its ground truth, the VSA over scene folders, and one
// clear error line for bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <string>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/eval/middlebury.hpp"
#include "videt/eval/scene.hpp"
#include "videt/image_io.hpp"

namespace {

namespace fs = std::filesystem;
using videt::test::CliResult;
using videt::test::data_path;
using videt::test::run_cli;

const std::string kTeddy = data_path("stereo/teddy");

// Teddy's ground truth as a PFM, with a band of holes and a band off by 3 px.
std::string write_teddy_estimate(const ScratchDir& dir) {
    const auto scene = videt::eval::read_scene(kTeddy);
    videt::ImageF32 d = videt::eval::load_ground_truth(scene).disparity;
    for (int y = 0; y < 50; ++y)
        for (int x = 0; x < d.width(); ++x) d(x, y) = std::numeric_limits<float>::infinity();
    for (int y = 50; y < 100; ++y)
        for (int x = 0; x < d.width(); ++x) d(x, y) += 3.0f;
    const std::string path = dir.file("teddy.pfm");
    videt::write_pfm(path, d);
    return path;
}

TEST(EvalCli, ScoresOneMapWithAndWithoutMasks) {
    ScratchDir dir;
    const std::string estimate = write_teddy_estimate(dir);
    const std::string gt = kTeddy + "/gt.png";

    CliResult r = run_cli("eval " + estimate + " " + gt + " --gt-scale 4 --json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["regions"].size(), 1u);
    const auto& all = j["regions"]["all"];
    // Rows 0..49 are holes, rows 50..99 are 3 px off: bad at 0.5/1/2 px, good at 4 px.
    const double holes = 100.0 - all["density_percent"].get<double>();
    EXPECT_GT(holes, 5.0);
    EXPECT_GT(all["bad_percent"]["2"].get<double>(), holes + 5.0);
    EXPECT_DOUBLE_EQ(all["bad_percent"]["0.5"].get<double>(), all["bad_percent"]["2"].get<double>());
    EXPECT_NEAR(all["bad_percent"]["4"].get<double>(), holes, 1e-9);
    EXPECT_EQ(all["bad_valid_percent"]["4"].get<double>(), 0.0);

    r = run_cli("eval " + estimate + " " + gt + " --gt-scale 4 --masks " + kTeddy + " --json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["regions"].size(), 3u);
    EXPECT_LT(j["regions"]["nonocc"]["scored_pixels"].get<long>(), j["regions"]["all"]["scored_pixels"].get<long>());
    EXPECT_LT(j["regions"]["disc"]["scored_pixels"].get<long>(), j["regions"]["nonocc"]["scored_pixels"].get<long>());

    r = run_cli("eval " + estimate + " " + gt + " --gt-scale 4 --masks " + kTeddy, dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* text : {"bad>1", "density", "MAE px", "\n  all ", "\n  nonocc ", "\n  disc "})
        EXPECT_NE(r.out.find(text), std::string::npos) << text << " in\n" << r.out;
}

TEST(EvalCli, RunsTheMatcherOverSceneFolders) {
    ScratchDir dir;
    const fs::path root = dir.path() / "scenes";
    fs::create_directories(root);
    for (const char* scene : {"venus", "tsukuba"})
        fs::create_directory_symlink(data_path(std::string("stereo/") + scene), root / scene);

    const CliResult r = run_cli("eval --scenes " + root.string() + " --threads 2 --json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "no progress line when stderr is not a terminal";
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["method"], "VSA");
    EXPECT_EQ(j["settings"]["threads"], 2);
    ASSERT_EQ(j["scenes"].size(), 2u);
    EXPECT_EQ(j["scenes"][0]["scene"], "tsukuba");  // sorted by folder
    EXPECT_EQ(j["scenes"][1]["scene"], "venus");
    for (const auto& s : j["scenes"]) {
        SCOPED_TRACE(s["scene"].get<std::string>());
        ASSERT_EQ(s["dense"].size(), 3u);
        ASSERT_EQ(s["semi_dense"].size(), 3u);
        const auto& dense = s["dense"]["all"];
        const auto& semi = s["semi_dense"]["all"];
        EXPECT_GT(s["time_ms"].get<double>(), 0.0);
        EXPECT_EQ(dense["density_percent"].get<double>(), 100.0);
        EXPECT_GT(semi["density_percent"].get<double>(), 50.0);
        EXPECT_LT(semi["density_percent"].get<double>(), 100.0);
        // A working matcher on these easy scenes: most pixels right; the semi-dense map's holes
        // count as bad in bad_percent but not in bad_valid_percent.
        EXPECT_LT(dense["bad_percent"]["1"].get<double>(), 25.0);
        EXPECT_LT(semi["bad_valid_percent"]["1"].get<double>(), 10.0);
        EXPECT_LT(semi["bad_valid_percent"]["1"].get<double>(), semi["bad_percent"]["1"].get<double>());
    }
    const double mean = j["mean"]["dense"]["all"]["bad_percent"]["1"].get<double>();
    const double a = j["scenes"][0]["dense"]["all"]["bad_percent"]["1"].get<double>();
    const double b = j["scenes"][1]["dense"]["all"]["bad_percent"]["1"].get<double>();
    EXPECT_DOUBLE_EQ(mean, (a + b) / 2);
    EXPECT_EQ(j["mean"]["dense"]["all"]["scene_count"], 2);

    const CliResult text = run_cli("eval --scenes " + root.string() + " --window 7", dir.path());
    ASSERT_EQ(text.exit_code, 0) << text.err;
    for (const char* needle : {"tsukuba", "venus", "mean over 2 scene(s)", "dense all", "semi-dense nonocc", "window 7"})
        EXPECT_NE(text.out.find(needle), std::string::npos) << needle << " in\n" << text.out;
}

TEST(EvalCli, BadInputGetsOneClearLine) {
    ScratchDir dir;
    const std::string estimate = write_teddy_estimate(dir);
    const std::string gt = kTeddy + "/gt.png";
    const auto expect_refused = [&](const std::string& args, const std::string& needle) {
        const CliResult r = run_cli("eval " + args, dir.path());
        EXPECT_NE(r.exit_code, 0) << args;
        EXPECT_EQ(r.err_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err << " expected: " << needle;
        EXPECT_EQ(r.out, "") << args;
    };
    expect_refused("", "--scenes");
    expect_refused(estimate + " " + gt, "--disparity-scale");
    expect_refused(estimate + " " + gt + " --gt-scale 0", "--disparity-scale");
    expect_refused(estimate + " " + gt + " --gt-scale 4 --window 5", "--window");
    expect_refused("--scenes " + data_path("stereo") + " --gt-scale 4", "--disparity-scale");
    expect_refused(dir.file("missing.pfm") + " " + gt + " --gt-scale 4", "missing.pfm");
    expect_refused(estimate + " " + data_path("stereo/tsukuba/gt.png") + " --gt-scale 16", "does not match");
    expect_refused(estimate + " " + gt + " --gt-scale 4 --masks " + data_path("stereo/venus"), "venus/all.png");
    expect_refused(estimate + " " + kTeddy + "/left.png --gt-scale 4", "left.png");
    expect_refused(gt + " " + gt + " --gt-scale 4", "PFM");
    expect_refused("--scenes " + dir.file("nowhere"), "nowhere");
    expect_refused("--scenes " + dir.path().string(), "no scene");
    expect_refused("--scenes " + data_path("stereo") + " --window 4", "--window");
}

}  // namespace
