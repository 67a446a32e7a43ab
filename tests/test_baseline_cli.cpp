// videt-baseline end to end (built only with OpenCV): OpenCV's matchers scored on real scenes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using videt::test::CliResult;
using videt::test::data_path;

CliResult run_baseline(const std::string& args, const ScratchDir& dir) {
    return videt::test::run_program(VIDET_BASELINE, args, dir.path());
}

const nlohmann::json& method(const nlohmann::json& j, const std::string& id) {
    for (const auto& m : j["methods"])
        if (m["method"] == id) return m;
    throw std::runtime_error("no method " + id);
}

TEST(BaselineCli, ScoresOpenCvMatchersOnScenes) {
    ScratchDir dir;
    const fs::path root = dir.path() / "scenes";
    fs::create_directories(root);
    for (const char* scene : {"tsukuba", "cones"})
        fs::create_directory_symlink(data_path(std::string("stereo/") + scene), root / scene);

    const CliResult r = run_baseline("--scenes " + root.string() + " --repeat 1 --json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["methods"].size(), 6u);
    for (const char* id : {"bm9", "bm15", "sgbm3"}) {
        SCOPED_TRACE(id);
        const auto& raw = method(j, id);
        const auto& filled = method(j, std::string(id) + "+fill");
        EXPECT_EQ(raw["settings"]["threads"], 1);
        ASSERT_EQ(raw["scenes"].size(), 2u);
        for (int s = 0; s < 2; ++s) {
            const auto& raw_all = raw["scenes"][s]["dense"]["all"];
            const auto& filled_all = filled["scenes"][s]["dense"]["all"];
            // The filled method's semi-dense map is the unfilled method's map.
            EXPECT_EQ(filled["scenes"][s]["semi_dense"]["all"], raw_all);
            EXPECT_FALSE(raw["scenes"][s].contains("semi_dense"));
            // Filling turns holes (bad) into mostly right pixels.
            EXPECT_LT(raw_all["density_percent"].get<double>(), 100.0);
            EXPECT_GT(filled_all["density_percent"].get<double>(), raw_all["density_percent"].get<double>());
            EXPECT_LT(filled_all["bad_percent"]["1"].get<double>(), raw_all["bad_percent"]["1"].get<double>());
            EXPECT_GT(raw["scenes"][s]["time_ms"].get<double>(), 0.0);
        }
    }
    // Semi-global matching beats block matching on both scenes, filled or not.
    for (int s = 0; s < 2; ++s)
        EXPECT_LT(method(j, "sgbm3+fill")["scenes"][s]["dense"]["all"]["bad_percent"]["1"].get<double>(),
                  method(j, "bm9+fill")["scenes"][s]["dense"]["all"]["bad_percent"]["1"].get<double>());
    // Plausible absolute levels for StereoBM 9x9 + fill on Tsukuba (about 9% bad > 1 px).
    const double tsukuba = method(j, "bm9+fill")["scenes"][1]["dense"]["all"]["bad_percent"]["1"].get<double>();
    EXPECT_EQ(method(j, "bm9+fill")["scenes"][1]["scene"], "tsukuba");
    EXPECT_GT(tsukuba, 3.0);
    EXPECT_LT(tsukuba, 20.0);
}

TEST(BaselineCli, TextSummaryAndBadInput) {
    ScratchDir dir;
    const fs::path root = dir.path() / "scenes";
    fs::create_directories(root);
    fs::create_directory_symlink(data_path("stereo/venus"), root / "venus");
    const CliResult text = run_baseline("--scenes " + root.string() + " --methods bm9,bm9+fill --repeat 1", dir);
    ASSERT_EQ(text.exit_code, 0) << text.err;
    for (const char* needle : {"StereoBM 9x9 + fill", "summary", "venus", "mean"})
        EXPECT_NE(text.out.find(needle), std::string::npos) << needle << " in\n" << text.out;
    EXPECT_EQ(text.out.find("sgbm"), std::string::npos);

    for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
             {"", "--scenes"},
             {"--scenes " + dir.file("nowhere"), "nowhere"},
             {"--scenes " + root.string() + " --methods bm7", "bm7"},
             {"--scenes " + root.string() + " --repeat 0", "--repeat"}}) {
        const CliResult r = run_baseline(args, dir);
        EXPECT_NE(r.exit_code, 0) << args;
        EXPECT_EQ(r.err_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
        EXPECT_EQ(r.out, "");
    }
}

}  // namespace
