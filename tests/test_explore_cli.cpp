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

namespace {

namespace fs = std::filesystem;

struct CliResult {
    int code = 0;
    std::string out, err;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

CliResult videt(const std::string& args) {
    const std::string dir = testing::TempDir();
    const std::string out = dir + "/cli_out.txt", err = dir + "/cli_err.txt";
    const std::string cmd = std::string(VIDET_CLI) + " " + args + " >" + out + " 2>" + err;
    CliResult r;
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

const std::string kTeddy = std::string(VIDET_DATA_DIR) + "/stereo/teddy/gt.png";

std::string tmp(const std::string& name) {
    const std::string p = testing::TempDir() + "/" + name;
    fs::remove(p);
    return p;
}

TEST(ExploreCli, ShortRunWritesTraceJsonPlotAndRelief) {
    const std::string trace = tmp("teddy.csv"), plot = tmp("teddy.svg"), ply = tmp("teddy.ply");
    const CliResult r = videt("explore " + kTeddy + " --gt-scale 4 --device three-wire --seconds 2 --trace " + trace +
                        " --plot " + plot + " --export-relief " + ply + " --seed 3 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const char* key : {"rms_z_minus_surface_in_contact_mm", "max_abs_z_minus_surface_in_contact_mm",
                            "contact_share", "max_penetration_mm", "clipped_share", "tension_min_n", "tension_max_n",
                            "ticks", "simulated_s_per_wall_s"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["ticks"], 2000);
    EXPECT_EQ(j["device"], "three-wire");
    const std::string csv = slurp(trace);
    EXPECT_EQ(csv.rfind("t_s,x_mm,y_mm,z_mm,proxy_x_mm", 0), 0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2001);
    EXPECT_NE(slurp(plot).find("<svg"), std::string::npos);
    EXPECT_EQ(slurp(ply).rfind("ply\n", 0), 0u);

    // The exported relief, explored again, renders the same surface: the same trace.
    const std::string trace2 = tmp("teddy_ply.csv");
    const CliResult again = videt("explore " + ply + " --device three-wire --seconds 2 --trace " + trace2 + " --seed 3");
    ASSERT_EQ(again.code, 0) << again.err;
    const std::string csv2 = slurp(trace2);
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
    const std::string a = tmp("det_a.csv"), b = tmp("det_b.csv");
    ASSERT_EQ(videt("explore " + kTeddy + " --gt-scale 4 --device four-wire --seconds 1 --trace " + a + " --seed 9").code, 0);
    ASSERT_EQ(videt("explore " + kTeddy + " --gt-scale 4 --device four-wire --seconds 1 --trace " + b + " --seed 9").code, 0);
    EXPECT_EQ(slurp(a), slurp(b));
}

void expect_refused(const std::string& args, const std::string& names, const std::string& output) {
    const CliResult r = videt(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.err.find(names), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(output)) << output;
}

TEST(ExploreCli, BadInputIsOneLineAndNoOutput) {
    const std::string trace = tmp("bad.csv");
    const std::string base = "explore " + kTeddy + " --gt-scale 4 --seconds 1 --trace " + trace;
    expect_refused(base + " --device five-wire", "--device", trace);
    expect_refused(base + " --path zigzag", "--path", trace);
    expect_refused(base + " --path line:1,2,3", "--path", trace);
    expect_refused(base + " --seconds -3", "--seconds", trace);
    expect_refused(base + " --crop-px 10,10,5000,20", "--crop-px", trace);
    expect_refused(base + " --width-mm 400", "--width-mm", trace);  // the raster of a relief beyond the workspace
    expect_refused(base + " --export-relief " + tmp("x.stl"), "--export-relief", trace);
    expect_refused("explore " + kTeddy + " --seconds 1 --trace " + trace, "--disparity-scale", trace);
    expect_refused("explore /nonexistent.pfm --seconds 1 --trace " + trace, "/nonexistent.pfm", trace);
    const std::string device = testing::TempDir() + "/collinear.json";
    std::ofstream(device) << R"({"anchors_mm": [[-200, 60, 100], [80, 60, 100], [360, 60, 100]]})";
    expect_refused(base + " --device " + device, "collinear.json", trace);
    expect_refused("explore " + kTeddy + " --gt-scale 4 --seconds 1 --trace /nonexistent-dir/t.csv", "/nonexistent-dir",
                   "/nonexistent-dir/t.csv");
}

}  // namespace
