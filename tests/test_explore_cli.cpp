// `videt explore` end to end: a short run writes the trace, picture and relief; the PLY it
// exports explores like the disparity it came from; bad input gives one line on stderr naming
// the option or file, a non-zero exit and no output file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <cmath>
#include <algorithm>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using videt::test::CliResult;
using videt::test::read_text;

// Each test writes only in its own scratch folder (CTest runs them in parallel).
CliResult videt(const std::string& args, const ScratchDir& dir) { return videt::test::run_cli(args, dir.path()); }

const std::string kTeddy = std::string(VIDET_DATA_DIR) + "/stereo/teddy/gt.png";

TEST(ExploreCli, ShortRunWritesTraceJsonPlotAndRelief) {
    const ScratchDir dir;
    const std::string trace = dir.file("teddy.csv"), plot = dir.file("teddy.svg"), ply = dir.file("teddy.ply");
    const CliResult r = videt("explore " + kTeddy + " --gt-scale 4 --device three-wire --seconds 2 --trace " + trace +
                        " --plot " + plot + " --export-relief " + ply + " --seed 3 --json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"rms_z_minus_surface_in_contact_mm", "max_abs_z_minus_surface_in_contact_mm",
                            "contact_share", "max_penetration_mm", "clipped_share", "tension_min_n", "tension_max_n",
                            "ticks", "simulated_s_per_wall_s"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["ticks"], 2000);
    EXPECT_EQ(j["device"], "three-wire");
    const std::string csv = read_text(trace);
    EXPECT_EQ(csv.rfind("t_s,x_mm,y_mm,z_mm,proxy_x_mm", 0), 0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2001);
    EXPECT_NE(read_text(plot).find("<svg"), std::string::npos);
    EXPECT_EQ(read_text(ply).rfind("ply\n", 0), 0u);

    // The exported relief, explored again, renders the same surface: the same trace.
    const std::string trace2 = dir.file("teddy_ply.csv");
    const CliResult again = videt("explore " + ply + " --device three-wire --seconds 2 --trace " + trace2 + " --seed 3", dir);
    ASSERT_EQ(again.exit_code, 0) << again.err;
    const std::string csv2 = read_text(trace2);
    // Heights round-trip through float: the two runs agree to float precision, tick by tick.
    std::istringstream a(csv), b(csv2);
    std::string la, lb;
    std::getline(a, la);
    std::getline(b, lb);
    EXPECT_EQ(la, lb);
    int rows = 0;
    double worst_z = 0.0;
    while (std::getline(a, la) && std::getline(b, lb)) {
        ++rows;
        std::vector<double> va, vb;
        std::istringstream fa(la), fb(lb);
        std::string cell;
        while (std::getline(fa, cell, ',')) va.push_back(std::stod(cell));
        while (std::getline(fb, cell, ',')) vb.push_back(std::stod(cell));
        ASSERT_EQ(va.size(), vb.size());
        worst_z = std::max(worst_z, std::abs(va[3] - vb[3]));
    }
    EXPECT_EQ(rows, 2000);
    EXPECT_LT(worst_z, 0.05);
}

TEST(ExploreCli, DeterministicForASeed) {
    const ScratchDir dir;
    const std::string a = dir.file("det_a.csv"), b = dir.file("det_b.csv");
    ASSERT_EQ(videt("explore " + kTeddy + " --gt-scale 4 --device four-wire --seconds 1 --trace " + a + " --seed 9", dir).exit_code, 0);
    ASSERT_EQ(videt("explore " + kTeddy + " --gt-scale 4 --device four-wire --seconds 1 --trace " + b + " --seed 9", dir).exit_code, 0);
    EXPECT_EQ(read_text(a), read_text(b));
}

void expect_refused(const ScratchDir& dir, const std::string& args, const std::string& names,
                    const std::string& output) {
    const CliResult r = videt(args, dir);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find(names), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(output)) << output;
}

TEST(ExploreCli, BadInputIsOneLineAndNoOutput) {
    const ScratchDir dir;
    const std::string trace = dir.file("bad.csv");
    const std::string base = "explore " + kTeddy + " --gt-scale 4 --seconds 1 --trace " + trace;
    expect_refused(dir, base + " --device five-wire", "--device", trace);
    expect_refused(dir, base + " --path zigzag", "--path", trace);
    expect_refused(dir, base + " --path line:1,2,3", "--path", trace);
    expect_refused(dir, base + " --seconds -3", "--seconds", trace);
    expect_refused(dir, base + " --crop-px 10,10,5000,20", "--crop-px", trace);
    expect_refused(dir, base + " --width-mm 400", "--width-mm", trace);  // the raster of a relief beyond the workspace
    expect_refused(dir, base + " --export-relief " + dir.file("x.stl"), "--export-relief", trace);
    expect_refused(dir, "explore " + kTeddy + " --seconds 1 --trace " + trace, "--disparity-scale", trace);
    expect_refused(dir, "explore /nonexistent.pfm --seconds 1 --trace " + trace, "/nonexistent.pfm", trace);
    const std::string device = dir.file("collinear.json");
    std::ofstream(device) << R"({"anchors_mm": [[-200, 60, 100], [80, 60, 100], [360, 60, 100]]})";
    expect_refused(dir, base + " --device " + device, "collinear.json", trace);
    expect_refused(dir, "explore " + kTeddy + " --gt-scale 4 --seconds 1 --trace /nonexistent-dir/t.csv", "/nonexistent-dir",
                   "/nonexistent-dir/t.csv");
}

}  // namespace
