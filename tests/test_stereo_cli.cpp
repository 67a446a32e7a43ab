// `videt stereo` end to end: outputs on a real pair, and one clear error line for bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/image_io.hpp"

using namespace videt;
using namespace videt::test;
namespace fs = std::filesystem;

namespace {
const std::string kLeft = data_path("stereo/tsukuba/left.png");
const std::string kRight = data_path("stereo/tsukuba/right.png");

void write_bytes(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

// Runs a failing stereo command: non-zero exit, one stderr line naming `needle`, no output.
void expect_refused(const std::string& args, const std::string& needle, const fs::path& dir) {
    const fs::path out = dir / "disp.pfm";
    const CliResult r = run_cli("stereo " + args + " -o " + out.string() + " --preview " + (dir / "p.png").string(), dir);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err << " expected: " << needle;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(dir / "p.png")) << args;
    EXPECT_EQ(r.out, "");
}
}  // namespace

TEST(StereoCli, WritesEveryOutputAndReportsJson) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const CliResult r = run_cli("stereo " + kLeft + " " + kRight + " --max-disparity 15 --threads 2 --repeat 3 --json -o " +
                                    (dir / "d.pfm").string() + " --semi-dense " + (dir / "s.pfm").string() +
                                    " --preview " + (dir / "p.png").string() + " --reasons " + (dir / "r.png").string(),
                                dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["width"], 384);
    EXPECT_EQ(j["height"], 288);
    EXPECT_EQ(j["max_disparity"], 15);
    EXPECT_EQ(j["threads"], 2);
    EXPECT_GT(j["compute_ms_median"].get<double>(), 0.0);
    EXPECT_GT(j["density_semi_dense"].get<double>(), 0.5);
    EXPECT_LT(j["density_semi_dense"].get<double>(), 1.0);
    EXPECT_EQ(j["density"].get<double>(), 1.0);
    for (const char* s : {"preprocess", "match", "validate", "subpixel", "median", "fill"})
        EXPECT_TRUE(j["stage_ms"].contains(s)) << s;
    const ImageF32 d = read_pfm((dir / "d.pfm").string());
    EXPECT_EQ(d.width(), 384);
    const ImageU8 preview = read_image8((dir / "p.png").string());
    EXPECT_EQ(preview.channels(), 1);
    // Brighter = nearer: the preview orders pixels as the disparity does, over 1..255.
    for (int y = 0; y < d.height(); y += 7)
        for (int x = 0; x + 13 < d.width(); x += 13) {
            const float a = d(x, y), b = d(x + 13, y);
            ASSERT_GE(preview(x, y), 1);
            if (a > b + 0.5f) {
                ASSERT_GT(preview(x, y), preview(x + 13, y));
            }
        }
    EXPECT_EQ(read_image8((dir / "r.png").string()).channels(), 3);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".part-"), std::string::npos);
}

TEST(StereoCli, BadInputGetsOneClearLineAndNoOutput) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string png = read_text(kLeft);
    write_bytes(dir / "truncated.png", png.substr(0, png.size() / 2));
    std::string corrupt = png;
    for (std::size_t i = png.size() / 3; i < png.size() / 3 + 64; ++i) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5A);
    write_bytes(dir / "corrupt.png", corrupt);
    write_bytes(dir / "text.png", "this is not an image\n");
    write_bytes(dir / "huge.pgm", "P5\n100000 100000\n255\n");
    write_bytes(dir / "empty.png", "");
    const std::string other = data_path("stereo/teddy/right.png");

    expect_refused(kLeft + " " + (dir / "missing.png").string(), "missing.png", dir);
    expect_refused((dir / "truncated.png").string() + " " + kRight, "truncated.png", dir);
    expect_refused((dir / "corrupt.png").string() + " " + kRight, "corrupt.png", dir);
    expect_refused((dir / "text.png").string() + " " + kRight, "text.png", dir);
    expect_refused((dir / "huge.pgm").string() + " " + kRight, "exceeds the limit", dir);
    expect_refused((dir / "empty.png").string() + " " + kRight, "empty.png", dir);
    expect_refused(kLeft + " " + other, "differs from the left image", dir);
    expect_refused(kLeft + " " + kRight + " --max-disparity 384", "--max-disparity", dir);
    expect_refused(kLeft + " " + kRight + " --window 8", "--window", dir);
    expect_refused(kLeft + " " + kRight + " --window 21", "--window", dir);
    expect_refused(kLeft + " " + kRight + " --window nine", "--window", dir);
    expect_refused(kLeft + " " + kRight + " --cost-truncation 0", "--cost-truncation", dir);
    expect_refused(kLeft + " " + kRight + " --cost-truncation 256", "--cost-truncation", dir);
    expect_refused(kLeft + " " + kRight + " --threads -2", "--threads", dir);
    expect_refused(kLeft + " " + kRight + " --nearest-mm 500", "--nearest-mm: needs --calibration", dir);
}

// A range that ends before the scene's nearest: Tsukuba's lamp and head are at 10..14 px. At
// --max-disparity 7, 10% of the matched pixels pile up at the last level: one warning line;
// at 15 (0.1% there) none. --json counts them always, as the --semi-dense map has them.
TEST(StereoCli, MoreThanOnePercentOfTheMatchedPixelsAtTheRangesLastDisparityIsWarned) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    for (const int max : {7, 15}) {
        SCOPED_TRACE(max);
        const CliResult r = run_cli("stereo " + kLeft + " " + kRight + " --max-disparity " + std::to_string(max) + " --json -o " +
                                        (dir / "d.pfm").string() + " --semi-dense " + (dir / "s.pfm").string(),
                                    dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        const ImageF32 semi = read_pfm((dir / "s.pfm").string());
        std::int64_t matched = 0, at_last = 0;
        for (std::size_t i = 0; i < semi.size(); ++i) {
            matched += std::isfinite(semi.data()[i]);
            at_last += std::isfinite(semi.data()[i]) && semi.data()[i] > max - 0.5f;
        }
        EXPECT_EQ(j["matched_pixels"].get<std::int64_t>(), matched);
        EXPECT_EQ(j["at_last_disparity_pixels"].get<std::int64_t>(), at_last);
        EXPECT_DOUBLE_EQ(j["at_last_disparity_share"].get<double>(), double(at_last) / double(matched));
        if (max == 7) {
            EXPECT_GT(at_last, matched / 20);
            EXPECT_EQ(r.err_lines(), 1) << r.err;
            EXPECT_NE(r.err.find("videt stereo: warning: 10.0% of the matched pixels are at the search range's last "
                                 "disparity (7 px)"),
                      std::string::npos)
                << r.err;
            EXPECT_NE(r.err.find("a larger --max-disparity (or --calibration C --nearest-mm Z)"), std::string::npos) << r.err;
        } else {
            EXPECT_GT(at_last, 0);
            EXPECT_LT(at_last, matched / 100);
            EXPECT_EQ(r.err, "");
        }
    }
}

TEST(StereoCli, UnwritableOutputIsAnErrorWithNoPartialFile) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const CliResult r = run_cli("stereo " + kLeft + " " + kRight + " --max-disparity 15 -o " +
                                    (dir / "no-such-dir" / "d.pfm").string(),
                                dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("d.pfm"), std::string::npos) << r.err;
}

TEST(StereoCli, WritesTheReliefModelOfThePairAndRefusesAnUnknownFormat) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    CliResult r = run_cli("stereo " + kLeft + " " + kRight + " --max-disparity 15 -o " + (dir / "d.pfm").string() +
                              " --relief " + (dir / "m.ply").string(),
                          dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_text(dir / "m.ply").substr(0, 4), "ply\n");
    r = run_cli("stereo " + kLeft + " " + kRight + " --max-disparity 15 -o " + (dir / "e.pfm").string() + " --relief " +
                    (dir / "m.xyz").string(),
                dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("m.xyz"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "e.pfm"));
}

// ---------------------------------------------------------------- JPEG views, tagged depth
namespace {
const std::string kSampleDir = data_path("calibration/opencv-stereo-sample");
const std::string kSampleCalibration = std::string(VIDET_SOURCE_DIR) + "/fuzz/seeds/calibration/opencv-sample.json";
}  // namespace

TEST(StereoCli, AJpegPairMatchesAsThePngsOfItsPixels) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string left = kSampleDir + "/left01.jpg", right = kSampleDir + "/right01.jpg";
    write_png((dir / "left.png").string(), read_image8(left));
    write_png((dir / "right.png").string(), read_image8(right));
    const std::string params = " --max-disparity 48 --threads 2 -o ";
    CliResult r = run_cli("stereo " + left + " " + right + params + (dir / "jpeg.pfm").string(), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_cli("stereo " + (dir / "left.png").string() + " " + (dir / "right.png").string() + params + (dir / "png.pfm").string(), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_text(dir / "jpeg.pfm"), read_text(dir / "png.pfm"));
    EXPECT_EQ(read_pfm((dir / "jpeg.pfm").string()).width(), 640);
}

TEST(StereoCli, DepthIsTaggedAndRefusedWhereADisparityIsRead) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string pair = kSampleDir + "/left01.jpg " + kSampleDir + "/right01.jpg --calibration " + kSampleCalibration;
    const fs::path depth = dir / "depth.pfm", disparity = dir / "disp.pfm";
    CliResult r = run_cli("stereo " + pair + " --max-disparity 48 -o " + disparity.string() + " --depth " + depth.string(), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::exists(depth.string() + ".json"));
    EXPECT_TRUE(is_tagged_depth_map(depth.string()));
    EXPECT_FALSE(is_tagged_depth_map(disparity.string()));
    const auto tag = nlohmann::json::parse(read_text(depth.string() + ".json"));
    EXPECT_EQ(tag["videt_map"], "depth");
    EXPECT_EQ(tag["unit"], "mm");
    EXPECT_EQ(tag["pfm_bytes"], fs::file_size(depth));

    // `videt relief DEPTH.pfm`: one line naming the file, no model; the disparity map works.
    r = run_cli("relief " + depth.string() + " -o " + (dir / "m.ply").string(), dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find(depth.string() + ": is a depth map (mm), written by videt stereo --depth"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("give the disparity map (videt stereo -o)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "m.ply"));
    r = run_cli("relief " + disparity.string() + " -o " + (dir / "m.ply").string(), dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;

    // A refused run writes neither the depth map nor its tag.
    const fs::path depth2 = dir / "depth2.pfm";
    r = run_cli("stereo " + pair + " --max-disparity 999 -o " + (dir / "d2.pfm").string() + " --depth " + depth2.string(), dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_FALSE(fs::exists(depth2));
    EXPECT_FALSE(fs::exists(depth2.string() + ".json"));
}
