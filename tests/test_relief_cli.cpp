// `videt relief` end to end: PFM and scaled-PNG input, the --json report, --render, and bad
// input failing with one line on stderr and no output file.
#include <gtest/gtest.h>

#include <algorithm>

#include "relief_support.hpp"
#include "videt/relief/relief_model.hpp"

using namespace videt;
using namespace videt::relief;

namespace {

std::string cli() { return VIDET_CLI; }
std::string q(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(ReliefCli, JsonReportsCountsAndBoundingBoxInMm) {
    relief_test::ScratchDir dir;
    const ImageF32 gt = relief_test::load_gt_disparity("teddy");
    write_pfm(dir / "teddy.pfm", gt);
    const std::string left = relief_test::scene_dir("teddy") + "/left.png";
    const auto r = relief_test::run_command(cli() + " relief " + q(dir / "teddy.pfm") + " -o " + q(dir / "teddy.glb") +
                                                " --texture " + q(left) + " --step 4 --width-mm 120 --height-mm 20 --json",
                                            dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto report = nlohmann::json::parse(r.out);
    ReliefParams p;
    p.step_px = 4;
    p.width_mm = 120;
    p.height_mm = 20;
    const ReliefModel m = ReliefModel::build(gt, p);
    EXPECT_EQ(report["vertices"].get<std::int64_t>(), m.stats().vertices);
    EXPECT_EQ(report["triangles"].get<std::int64_t>(), m.stats().triangles);
    EXPECT_NEAR(report["bbox_mm"]["min"][0].get<double>(), 0.0, 0.1);
    EXPECT_NEAR(report["bbox_mm"]["max"][0].get<double>(), 120.0, 0.1);
    EXPECT_NEAR(report["bbox_mm"]["max"][1].get<double>(), m.extent_y_mm(), 0.1);
    EXPECT_NEAR(report["bbox_mm"]["max"][2].get<double>(), 20.0, 0.1);
    EXPECT_EQ(report["samples"]["invalid"].get<std::int64_t>(), m.stats().invalid_samples);
    EXPECT_EQ(report["samples"]["filled"].get<std::int64_t>(), m.stats().invalid_samples);
    EXPECT_TRUE(std::filesystem::exists(dir / "teddy.glb"));

    // The STL's box includes its base.
    const auto s = relief_test::run_command(cli() + " relief " + q(dir / "teddy.pfm") + " -o " + q(dir / "teddy.stl") +
                                                " --step 4 --base-mm 2.5 --map compressed --invalid drop --json",
                                            dir);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto stl = nlohmann::json::parse(s.out);
    EXPECT_NEAR(stl["bbox_mm"]["min"][2].get<double>(), -2.5, 1e-6);
    EXPECT_NEAR(stl["bbox_mm"]["max"][0].get<double>(), 160.0, 0.1);
    EXPECT_NEAR(stl["bbox_mm"]["max"][2].get<double>(), 30.0, 0.1);
    EXPECT_EQ(stl["mapping"]["kind"], "compressed");
    EXPECT_GT(stl["samples"]["dropped_cells"].get<std::int64_t>(), 0);
}

TEST(ReliefCli, ScaledPngDisparityEqualsThePfm) {
    relief_test::ScratchDir dir;
    write_pfm(dir / "cones.pfm", relief_test::load_gt_disparity("cones"));
    const std::string gt = relief_test::scene_dir("cones") + "/gt.png";
    const auto a = relief_test::run_command(cli() + " relief " + q(dir / "cones.pfm") + " -o " + q(dir / "a.ply") + " --json", dir);
    const auto b = relief_test::run_command(
        cli() + " relief " + q(gt) + " --disparity-scale 4 -o " + q(dir / "b.ply") + " --render " + q(dir / "b.png") +
            " --render-size 160x120",
        dir);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_NE(b.out.find("videt relief:"), std::string::npos);  // one summary line without --json
    EXPECT_EQ(relief_test::read_text(dir / "a.ply"), relief_test::read_text(dir / "b.ply"));
    const ImageU8 render = read_image8(dir / "b.png");
    EXPECT_EQ(render.width(), 160);
    EXPECT_EQ(render.height(), 120);
}

TEST(ReliefCli, BadInputFailsWithOneLineAndNoOutput) {
    relief_test::ScratchDir dir;
    write_pfm(dir / "d.pfm", relief_test::load_gt_disparity("teddy"));
    write_png(dir / "small.png", ImageU8(10, 10, 3));
    relief_test::run_command("printf 'not an image' > " + q(dir / "junk.pfm"), dir);
    const std::string d = q(dir / "d.pfm"), out = q(dir / "out.stl");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {d + " -o " + out + " --width-mm -5", "--width-mm"},
        {d + " -o " + out + " --height-mm 0", "--height-mm"},
        {d + " -o " + out + " --step 0", "--step"},
        {d + " -o " + out + " --base-mm 0", "--base-mm"},
        {d + " -o " + out + " --map cubic", "--map"},
        {d + " -o " + out + " --invalid maybe", "--invalid"},
        {d + " -o " + q(dir / "out.xyz"), "out.xyz"},
        {d + " -o " + out + " --texture " + q(dir / "small.png"), "small.png"},
        {d + " -o " + out + " --texture " + q(dir / "nothere.png"), "nothere.png"},
        {d + " -o " + out + " --render-size big", "--render-size"},
        {q(dir / "junk.pfm") + " -o " + out, "junk.pfm"},
        {q(dir / "missing.pfm") + " -o " + out, "missing.pfm"},
        {q(relief_test::scene_dir("teddy") + "/gt.png") + " -o " + out, "--disparity-scale"},
        {d, "nothing to write"},
        {d + " -o " + q(dir / "no/such/dir/out.glb"), "out.glb"},
    };
    for (const auto& [args, expected] : cases) {
        const auto r = relief_test::run_command(cli() + " relief " + args, dir);
        EXPECT_NE(r.exit_code, 0) << args;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(r.out, "") << args;
    }
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"cmd.err", "cmd.out", "d.pfm", "junk.pfm", "small.png"}));
}

TEST(ReliefCli, ADepthMapIsRefusedNamingTheFileAndNoModelIsWritten) {
    relief_test::ScratchDir dir;
    const ImageF32 d = relief_test::load_gt_disparity("teddy");
    ImageF32 depth(d.width(), d.height(), 1);
    for (std::size_t k = 0; k < d.size(); ++k) depth.data()[k] = 3740.0f * 160.0f / d.data()[k];  // f·B / d
    write_depth_pfm(dir / "depth.pfm", depth);
    const auto r = relief_test::run_command(cli() + " relief " + q(dir / "depth.pfm") + " -o " + q(dir / "m.stl"), dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(dir / "depth.pfm" + ": is a depth map (mm), written by videt stereo --depth"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "m.stl"));
    // The same map without its tag is a (nonsensical) disparity map, read as such: the tag is what tells.
    std::filesystem::remove(dir / "depth.pfm.json");
    EXPECT_EQ(relief_test::run_command(cli() + " relief " + q(dir / "depth.pfm") + " -o " + q(dir / "m.stl"), dir).exit_code, 0);
}
