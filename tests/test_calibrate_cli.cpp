// `videt calibrate`, `videt rectify`, and `--calibration` on `videt stereo` and `videt run`, end to
// end: OpenCV's stereo sample (data/calibration/opencv-stereo-sample), and one clear line for
// bad input with nothing written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/image_io.hpp"

using namespace videt;
using namespace videt::test;
namespace fs = std::filesystem;

namespace {

const std::string kSample = data_path("calibration/opencv-stereo-sample");
const int kPairs[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};

std::string sample(const char* side, int k) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", side, k);
    return kSample + "/" + name;
}

std::string calibrate_args(const std::string& left, const std::string& right, const fs::path& out) {
    return "calibrate --board 9x6 --square-mm 25 --left '" + left + "' --right '" + right + "' -o " + out.string();
}

// The sample's pair k as PNG (the core reads PNG and PNM; the sample is JPEG).
void write_png_pair(int k, const std::string& left, const std::string& right) {
    cv::imwrite(left, cv::imread(sample("left", k), cv::IMREAD_GRAYSCALE));
    cv::imwrite(right, cv::imread(sample("right", k), cv::IMREAD_GRAYSCALE));
}

// The sample's calibration, made once per test into dir/calib.json.
std::string sample_calibration(const fs::path& dir) {
    const CliResult r = run_cli(calibrate_args(kSample + "/left*.jpg", kSample + "/right*.jpg", dir / "calib.json"), dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return (dir / "calib.json").string();
}

std::vector<cv::Point2f> corners_in(const std::string& png) {
    const cv::Mat gray = cv::imread(png, cv::IMREAD_GRAYSCALE);
    std::vector<cv::Point2f> c;
    if (!cv::findChessboardCorners(gray, cv::Size(9, 6), c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return {};
    cv::cornerSubPix(gray, c, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    return c;
}

// A failing command: non-zero exit, one stderr line holding every needle, none of `outputs` written.
void expect_refused(const CliResult& r, const std::vector<std::string>& needles, const std::vector<fs::path>& outputs) {
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "stderr: " << r.err << " expected: " << n;
    for (const fs::path& p : outputs) EXPECT_FALSE(fs::exists(p)) << p;
}

// dir/PREFIXk.png (built with snprintf: g++ 12 warns falsely, -Wrestrict, on "l" + std::string).
std::string numbered(const fs::path& dir, const char* prefix, int k) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%d.png", prefix, k);
    return (dir / name).string();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(CalibrateCli, OpenCvsSampleFindsEveryPairWithItsRmsAndRectifiedRowsAgreeWithinAQuarterPixel) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const CliResult r = run_cli(calibrate_args(kSample + "/left*.jpg", kSample + "/right*.jpg", dir / "calib.json") +
                                    " --coverage " + (dir / "coverage.png").string() + " --json",
                                dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["views_used"], 13);
    EXPECT_EQ(j["rejected"].size(), 0u);
    // OpenCV's stereo_calib flags give 0.634 px on this sample (its README, OpenCV 4.6).
    EXPECT_LE(j["rms_px"].get<double>(), 0.6345);
    EXPECT_LE(j["rectified_row_offset_px"].get<double>(), 0.25);
    // Each camera alone fits its own corners at least as well as the pair fits both (0.44, 0.78 px).
    EXPECT_GT(j["rms_left_alone_px"].get<double>(), 0.2);
    EXPECT_LT(j["rms_left_alone_px"].get<double>(), j["rms_right_alone_px"].get<double>());
    EXPECT_LT(j["rms_right_alone_px"].get<double>(), 1.0);
    EXPECT_GT(j["focal_px"].get<double>(), 300.0);
    EXPECT_NEAR(j["baseline_mm"].get<double>(), 3.34 * 25, 0.05 * 25);  // 3.34 squares
    // The disparity of the nearest depths and the --max-disparity each needs: ⌈f·B / Z⌉ + 1.
    const double fb = j["focal_baseline_px_mm"].get<double>();
    ASSERT_EQ(j["disparity_range"].size(), 3u);
    for (const nlohmann::json& range : j["disparity_range"]) {
        const double z = range["nearest_mm"].get<double>();
        EXPECT_NEAR(range["disparity_px"].get<double>(), fb / z, 1e-9 * fb / z) << z;
        EXPECT_EQ(range["max_disparity"].get<int>(), static_cast<int>(std::ceil(fb / z)) + 1) << z;
        EXPECT_TRUE(range["searchable"].get<bool>()) << z;
    }
    EXPECT_EQ(j["disparity_range"][0]["nearest_mm"], 300.0);
    EXPECT_NEAR(j["default_max_disparity_reaches_mm"].get<double>(), fb / 63, 1e-6);
    EXPECT_EQ(read_image8((dir / "coverage.png").string()).width(), 2 * 640);
    const nlohmann::json file = nlohmann::json::parse(read_text(dir / "calib.json"));
    for (const char* key : {"image_width", "left", "right", "R", "T", "rectification", "focal_px", "baseline_mm", "rms_px",
                            "views", "rejected"})
        EXPECT_TRUE(file.contains(key)) << key;
    EXPECT_EQ(file["views"].size(), 13u);
    // The warning the sample earns: no corner near the left border.
    EXPECT_NE(r.err.find("warning: the boards covered"), std::string::npos) << r.err;

    // Rectified by the core's maps (videt rectify), the corners found again lie on the same rows.
    double sum = 0;
    int n = 0;
    for (const int k : kPairs) {
        write_png_pair(k, dir / "l.png", dir / "r.png");
        const CliResult rr = run_cli("rectify " + (dir / "l.png").string() + " " + (dir / "r.png").string() +
                                         " --calibration " + (dir / "calib.json").string() + " --out-left " +
                                         (dir / "rl.png").string() + " --out-right " + (dir / "rr.png").string(),
                                     dir);
        ASSERT_EQ(rr.exit_code, 0) << rr.err;
        const auto cl = corners_in(dir / "rl.png"), cr = corners_in(dir / "rr.png");
        if (cl.empty() || cr.empty()) continue;
        for (std::size_t i = 0; i < cl.size(); ++i, ++n) sum += std::abs(cl[i].y - cr[i].y);
    }
    ASSERT_GT(n, 54 * 10);
    std::printf("rectified by videt rectify: mean |y_left - y_right| %.3f px over %d corners\n", sum / n, n);
    EXPECT_LE(sum / n, 0.25);
}

TEST(CalibrateCli, TooFewViewsWithABoardNamesTheImagesThatHadNone) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    for (int k = 0; k < 4; ++k) write_png_pair(kPairs[k], numbered(dir, "l", k), numbered(dir, "r", k));
    write_png(dir / "l4.png", ImageU8(640, 480, 1, 128));  // no board in either view
    write_png(dir / "r4.png", ImageU8(640, 480, 1, 128));
    write_png_pair(kPairs[5], dir / "l5.png", dir / "r5.png");
    write_png(dir / "r5.png", ImageU8(640, 480, 1, 90));   // none in the right view
    const CliResult r = run_cli(calibrate_args((dir / "l*.png").string(), (dir / "r*.png").string(), dir / "c.json") +
                                    " --coverage " + (dir / "cov.png").string(),
                                dir);
    expect_refused(r, {"too few views with a 9x6 board: 4 of 6 pairs (at least 6 needed)", "l4.png and " , "r4.png", "r5.png"},
                   {dir / "c.json", dir / "cov.png"});
    EXPECT_EQ(r.err.find("l5.png"), std::string::npos) << r.err;  // its left view had the board
}

// The sample's first 6 pairs leave no corner near the left border: the left lens's fit folds back
// 14 px before the image's corner. Refused, with what to do, and nothing written.
TEST(CalibrateCli, AFitWhoseDistortionFoldsInsideTheImageIsRefusedWithWhatToDo) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const CliResult r = run_cli(calibrate_args(kSample + "/left0[1-6].jpg", kSample + "/right0[1-6].jpg", dir / "c.json") +
                                    " --coverage " + (dir / "cov.png").string(),
                                dir);
    expect_refused(r,
                   {"calibration: left.distortion: not invertible over the image: the distortion folds back at",
                    "add views with the board near the image's edges and corners"},
                   {dir / "c.json", dir / "cov.png"});
}

TEST(CalibrateCli, LeftAndRightCountsOrSizesThatDifferAreRefused) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const fs::path out = dir / "c.json";
    CliResult r = run_cli(calibrate_args(kSample + "/left0*.jpg", kSample + "/right1*.jpg", out), dir);
    expect_refused(r, {"--left: 9 images, --right: 4"}, {out});
    for (int k = 0; k < 3; ++k) write_png_pair(kPairs[k], numbered(dir, "l", k), numbered(dir, "r", k));
    write_png(dir / "r1.png", ImageU8(320, 240, 1, 128));
    r = run_cli(calibrate_args((dir / "l*.png").string(), (dir / "r*.png").string(), out), dir);
    expect_refused(r, {"r1.png: 320x240, not the 640x480 of", "l0.png"}, {out});
    r = run_cli(calibrate_args((dir / "nothing*.png").string(), (dir / "r*.png").string(), out), dir);
    expect_refused(r, {"--left", "nothing*.png': no file matches"}, {out});
    r = run_cli("calibrate --board 9x9 --square-mm 25 --left '" + kSample + "/left*.jpg' --right '" + kSample +
                    "/right*.jpg' -o " + out.string(),
                dir);
    expect_refused(r, {"--board"}, {out});
}

TEST(CalibrateCli, ABadCalibrationFileIsNamedByStereoRectifyAndRun) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string calib = sample_calibration(dir);
    write_png_pair(1, dir / "l.png", dir / "r.png");
    const std::string tsukuba = data_path("stereo/tsukuba/left.png") + " " + data_path("stereo/tsukuba/right.png");
    write_text(dir / "broken.json", "{\"format\": \"videt-stereo-calibration\", \"image_width\": 640,");
    std::string nonfinite = read_text(calib);
    nonfinite.replace(nonfinite.find("\"baseline_mm\""), 0, "\"x\": 0, ");
    nonfinite.replace(nonfinite.find("\"T\": [") + 6, 0, "1e999, ");
    write_text(dir / "nonfinite.json", nonfinite);
    // Issue 29's useless rectifications (they ran with exit 0 and wrote outputs), from the
    // sample's own file with one value changed.
    const nlohmann::json good = nlohmann::json::parse(read_text(calib));
    auto variant = [&](const std::string& name, const std::function<void(nlohmann::json&)>& change) {
        nlohmann::json j = good;
        change(j);
        write_text(dir / name, j.dump(2));
        return (dir / name).string();
    };
    const nlohmann::json zero3 = nlohmann::json::array({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
    const std::string r1_zero = variant("r1-zero.json", [&](nlohmann::json& j) { j["rectification"]["R1"] = zero3; });
    const std::string q_zero = variant("q-zero.json", [&](nlohmann::json& j) {
        j["rectification"]["Q"] = nlohmann::json::array({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}});
    });
    const std::string t_zero = variant("t-zero.json", [&](nlohmann::json& j) { j["T"] = nlohmann::json::array({0, 0, 0}); });
    const std::string k1_huge = variant("k1-huge.json", [&](nlohmann::json& j) { j["left"]["distortion"][0] = 1e300; });
    const std::string f_huge = variant("f-huge.json", [&](nlohmann::json& j) {
        j["right"]["camera_matrix"][0][0] = 1e300;
        j["right"]["camera_matrix"][1][1] = 1e300;
    });
    const fs::path d = dir / "d.pfm", z = dir / "z.pfm", a = dir / "a.png", b = dir / "b.png";
    const std::string pair = (dir / "l.png").string() + " " + (dir / "r.png").string();
    const struct {
        std::string inputs, calibration, needle;
    } cases[] = {
        {pair, (dir / "broken.json").string(), "broken.json: "},
        {pair, (dir / "nonfinite.json").string(), "nonfinite.json: T[0]: number overflow"},
        {pair, (dir / "missing.json").string(), "missing.json"},
        {tsukuba, calib, "calib.json: a calibration for 640x480 images, not 384x288"},
        {pair, r1_zero, "r1-zero.json: rectification.R1: not a rotation"},
        {pair, q_zero, "q-zero.json: rectification.Q: Q[0][0] is 0, not 1"},
        {pair, t_zero, "t-zero.json: T: |T| 0 mm is not a baseline"},
        {pair, k1_huge, "k1-huge.json: left.distortion: the distortion scales the image's border by"},
        {pair, f_huge, "f-huge.json: right.camera_matrix: fx 1e+300 px gives a field of view of"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.needle);
        expect_refused(run_cli("stereo " + c.inputs + " --calibration " + c.calibration + " -o " + d.string() + " --depth " + z.string(), dir),
                       {c.needle}, {d, z});
        expect_refused(run_cli("rectify " + c.inputs + " --calibration " + c.calibration + " --out-left " + a.string() +
                                   " --out-right " + b.string(), dir),
                       {c.needle}, {a, b});
    }
    fs::copy_file(data_path("stereo/tsukuba/left.png"), dir / "tl_0.png");
    fs::copy_file(data_path("stereo/tsukuba/right.png"), dir / "tr_0.png");
    expect_refused(run_cli("run --simulated --seconds 1 --source pairs:" + (dir / "tl_%d.png").string() + "," +
                               (dir / "tr_%d.png").string() + " --calibration " + calib + " --record " + (dir / "rec").string(),
                           dir),
                   {"calib.json: a calibration for 640x480 images, not 384x288"}, {dir / "rec"});
    fs::copy_file(dir / "l.png", dir / "l_0.png");
    fs::copy_file(dir / "r.png", dir / "r_0.png");
    for (const std::string& bad : {r1_zero, q_zero, k1_huge})
        expect_refused(run_cli("run --simulated --seconds 1 --source pairs:" + (dir / "l_%d.png").string() + "," +
                                   (dir / "r_%d.png").string() + " --calibration " + bad + " --record " + (dir / "rec").string(),
                               dir),
                       {bad + ": "}, {dir / "rec"});
    expect_refused(run_cli("stereo " + pair + " -o " + d.string() + " --depth " + z.string(), dir), {"--depth: needs --calibration"}, {d, z});
}

TEST(CalibrateCli, StereoWithACalibrationMatchesTheRectifiedPairAndWritesMetricDepth) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string calib = sample_calibration(dir);
    write_png_pair(3, dir / "l.png", dir / "r.png");
    const std::string pair = (dir / "l.png").string() + " " + (dir / "r.png").string();
    CliResult r = run_cli("stereo " + pair + " --calibration " + calib + " -o " + (dir / "d.pfm").string() + " --depth " +
                              (dir / "z.pfm").string() + " --json",
                          dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double fb = nlohmann::json::parse(r.out)["focal_baseline_px_mm"].get<double>();
    r = run_cli("rectify " + pair + " --calibration " + calib + " --out-left " + (dir / "rl.png").string() + " --out-right " +
                    (dir / "rr.png").string(),
                dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_cli("stereo " + (dir / "rl.png").string() + " " + (dir / "rr.png").string() + " -o " + (dir / "ref.pfm").string(), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const ImageF32 disparity = read_pfm((dir / "d.pfm").string()), depth = read_pfm((dir / "z.pfm").string());
    EXPECT_EQ(disparity, read_pfm((dir / "ref.pfm").string()));  // rectified first, then the same VSA
    std::size_t finite = 0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const float dd = disparity.data()[i];
        if (!(dd > 0.0f)) continue;
        ++finite;
        ASSERT_NEAR(depth.data()[i], fb / dd, 1e-4 * fb / dd) << i;
    }
    EXPECT_GT(finite, depth.size() / 2);
}

namespace {

// Median over the board's corners (found in the rectified left view) of the depth map's value
// over the corner's true depth, from solvePnP with the rectified camera and 25 mm squares.
double board_depth_ratio(const fs::path& rectified_left, const nlohmann::json& calib, const ImageF32& depth) {
    const std::vector<cv::Point2f> corners = corners_in(rectified_left);
    if (corners.empty()) return NAN;
    const nlohmann::json& p1 = calib["rectification"]["P1"];
    const cv::Mat k = (cv::Mat_<double>(3, 3) << p1[0][0].get<double>(), 0, p1[0][2].get<double>(), 0,
                       p1[1][1].get<double>(), p1[1][2].get<double>(), 0, 0, 1);
    std::vector<cv::Point3f> board;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 9; ++j) board.emplace_back(25.0f * j, 25.0f * i, 0.0f);
    cv::Mat rvec, tvec, r;
    cv::solvePnP(board, corners, k, cv::Mat(), rvec, tvec);
    cv::Rodrigues(rvec, r);
    std::vector<double> ratios;
    for (std::size_t i = 0; i < board.size(); ++i) {
        const cv::Mat x = r * (cv::Mat_<double>(3, 1) << board[i].x, board[i].y, board[i].z) + tvec;
        const float z = depth(static_cast<int>(std::lround(corners[i].x)), static_cast<int>(std::lround(corners[i].y)));
        if (std::isfinite(z)) ratios.push_back(z / x.at<double>(2));
    }
    std::sort(ratios.begin(), ratios.end());
    return ratios.empty() ? NAN : ratios[ratios.size() / 2];
}

// Pixels of a semi-dense map: matched (finite), and above `max_disparity` − 0.5 px.
std::pair<std::int64_t, std::int64_t> matched_and_at_last(const ImageF32& semi_dense, int max_disparity) {
    std::int64_t matched = 0, at_last = 0;
    for (std::size_t i = 0; i < semi_dense.size(); ++i) {
        const float d = semi_dense.data()[i];
        matched += std::isfinite(d);
        at_last += std::isfinite(d) && d > max_disparity - 0.5f;
    }
    return {matched, at_last};
}

}  // namespace

// Issue 29, point 11: the sample's board sits nearer than the default range (63 px) reaches, its
// depth came out several times too far, and nothing warned. Now the warning names the share at
// the range's end, and --nearest-mm sets a range from the calibration that fits the board.
TEST(CalibrateCli, ARangeTooShortIsWarnedAndNearestMmSetsOneFromTheCalibration) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const CliResult cal = run_cli(calibrate_args(kSample + "/left*.jpg", kSample + "/right*.jpg", dir / "calib.json"), dir);
    ASSERT_EQ(cal.exit_code, 0) << cal.err;
    EXPECT_NE(cal.out.find("300 mm 142.1 px (--max-disparity 144), 500 mm 85.3 px (--max-disparity 87), 1000 mm 42.6 px "
                           "(--max-disparity 44)"),
              std::string::npos)
        << cal.out;
    EXPECT_NE(cal.out.find("the default --max-disparity 63 reaches down to 677 mm"), std::string::npos) << cal.out;
    const std::string calib = (dir / "calib.json").string();
    const nlohmann::json file = nlohmann::json::parse(read_text(calib));
    // f and B by hand from the file's P1 and P2; the board's corners are 210..428 mm away.
    const double f = file["rectification"]["P1"][0][0].get<double>();
    const double fb = -file["rectification"]["P2"][0][3].get<double>() * f / file["rectification"]["P2"][0][0].get<double>();
    const int expected_max = static_cast<int>(std::ceil(fb / 200.0)) + 1;
    EXPECT_EQ(expected_max, 215);

    write_png_pair(1, dir / "l.png", dir / "r.png");
    const std::string pair = (dir / "l.png").string() + " " + (dir / "r.png").string() + " --calibration " + calib;
    ASSERT_EQ(run_cli("rectify " + pair + " --out-left " + (dir / "rl.png").string() + " --out-right " + (dir / "rr.png").string(), dir)
                  .exit_code,
              0);
    const std::string outputs = " -o " + (dir / "d.pfm").string() + " --semi-dense " + (dir / "s.pfm").string() + " --depth " +
                                (dir / "z.pfm").string() + " --json";
    // The default range: warned, counted in --json as the semi-dense map has it.
    CliResult r = run_cli("stereo " + pair + outputs, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["max_disparity"], 63);
    auto [matched, at_last] = matched_and_at_last(read_pfm((dir / "s.pfm").string()), 63);
    EXPECT_EQ(j["matched_pixels"].get<std::int64_t>(), matched);
    EXPECT_EQ(j["at_last_disparity_pixels"].get<std::int64_t>(), at_last);
    EXPECT_GT(j["at_last_disparity_share"].get<double>(), 0.01);  // 2.5%
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("videt stereo: warning: 2.5% of the matched pixels are at the search range's last disparity (63 px)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("(677 mm with the calibration)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--nearest-mm"), std::string::npos) << r.err;
    const double ratio_63 = board_depth_ratio(dir / "rl.png", file, read_pfm((dir / "z.pfm").string()));
    // --nearest-mm 200: the range from f·B, no warning, the board's depth right.
    r = run_cli("stereo " + pair + " --nearest-mm 200" + outputs, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["max_disparity"].get<int>(), expected_max);
    EXPECT_NEAR(j["nearest_depth_mm"].get<double>(), fb / expected_max, 1e-6);
    std::tie(matched, at_last) = matched_and_at_last(read_pfm((dir / "s.pfm").string()), expected_max);
    EXPECT_EQ(j["at_last_disparity_pixels"].get<std::int64_t>(), at_last);
    EXPECT_LT(j["at_last_disparity_share"].get<double>(), 0.01);
    EXPECT_EQ(r.err, "");
    const double ratio_200 = board_depth_ratio(dir / "rl.png", file, read_pfm((dir / "z.pfm").string()));
    std::printf("board depth measured / true (median over its corners): %.3f at --max-disparity 63, %.3f at --nearest-mm 200\n",
                ratio_63, ratio_200);
    EXPECT_GT(ratio_63, 2.0);  // 2.9: matched too far
    EXPECT_NEAR(ratio_200, 1.0, 0.02);

    // videt run: counted per frame in its metrics, warned once.
    fs::copy_file(dir / "l.png", dir / "l_0.png");
    fs::copy_file(dir / "r.png", dir / "r_0.png");
    write_png_pair(3, dir / "l_1.png", dir / "r_1.png");
    const std::string run = "run --simulated --seconds 5 --json --source pairs:" + (dir / "l_%d.png").string() + "," +
                            (dir / "r_%d.png").string() + " --calibration " + calib;
    r = run_cli(run, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["saturated_frames"], 2);
    EXPECT_GT(j["at_last_disparity_pixels"].get<double>(), 0.01 * j["matched_pixels"].get<double>());
    EXPECT_NE(r.err.find("videt run: warning: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(over the run; in 2 of 2 frames more than 1%) are at the search range's last disparity (63 px)"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("warning", r.err.find("warning") + 1), std::string::npos) << "warned more than once: " << r.err;
    r = run_cli(run + " --nearest-mm 200", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["max_disparity"].get<int>(), expected_max);
    EXPECT_EQ(j["saturated_frames"], 0);
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(CalibrateCli, NearestMmIsRefusedWithoutACalibrationWithMaxDisparityOrBeyondTheMatcher) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string calib = sample_calibration(dir);
    write_png_pair(1, dir / "l.png", dir / "r.png");
    const std::string pair = (dir / "l.png").string() + " " + (dir / "r.png").string();
    const fs::path d = dir / "d.pfm";
    expect_refused(run_cli("stereo " + pair + " --nearest-mm 300 -o " + d.string(), dir),
                   {"--nearest-mm: needs --calibration"}, {d});
    expect_refused(run_cli("stereo " + pair + " --calibration " + calib + " --nearest-mm 300 --max-disparity 100 -o " + d.string(), dir),
                   {"--nearest-mm: not with --max-disparity"}, {d});
    expect_refused(run_cli("stereo " + pair + " --calibration " + calib + " --nearest-mm 60 -o " + d.string(), dir),
                   {"--nearest-mm: 60 mm is at 710.5 px of disparity", "more than the matcher searches in 640 px wide views (639 px, down to 67 mm)"},
                   {d});
    expect_refused(run_cli("stereo " + pair + " --calibration " + calib + " --nearest-mm -3 -o " + d.string(), dir),
                   {"--nearest-mm: must be a positive depth in mm (got -3)"}, {d});
    fs::copy_file(dir / "l.png", dir / "l_0.png");
    fs::copy_file(dir / "r.png", dir / "r_0.png");
    const std::string run = "run --simulated --seconds 1 --source pairs:" + (dir / "l_%d.png").string() + "," +
                            (dir / "r_%d.png").string() + " --record " + (dir / "rec").string();
    expect_refused(run_cli(run + " --nearest-mm 300", dir), {"--nearest-mm: needs --calibration"}, {dir / "rec"});
    expect_refused(run_cli(run + " --calibration " + calib + " --nearest-mm 300 --max-disparity 31", dir),
                   {"--nearest-mm: not with --max-disparity"}, {dir / "rec"});
    expect_refused(run_cli(run + " --calibration " + calib + " --nearest-mm 60", dir), {"--nearest-mm: 60 mm is at 710.5 px"},
                   {dir / "rec"});
}

TEST(CalibrateCli, RunRectifiesAPairsSourceLikeStereo) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string calib = sample_calibration(dir);
    write_png_pair(3, dir / "l_0.png", dir / "r_0.png");
    write_png_pair(5, dir / "l_1.png", dir / "r_1.png");
    const fs::path rec = dir / "rec";
    CliResult r = run_cli("run --simulated --seconds 5 --json --source pairs:" + (dir / "l_%d.png").string() + "," +
                              (dir / "r_%d.png").string() + " --calibration " + calib + " --record " + rec.string(),
                          dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 2);
    for (int k = 0; k < 2; ++k) {
        const std::string n = std::to_string(k);
        r = run_cli("stereo " + (dir / ("l_" + n + ".png")).string() + " " + (dir / ("r_" + n + ".png")).string() +
                        " --calibration " + calib + " -o " + (dir / "d.pfm").string(),
                    dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(read_pfm((rec / "disparity" / ("frame_00000" + n + ".pfm")).string()), read_pfm((dir / "d.pfm").string()))
            << "frame " << k;
    }
}

TEST(CalibrateCli, OutputsNeverLandOnTheirInputs) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    const std::string calib = sample_calibration(dir);
    write_png_pair(1, dir / "l.png", dir / "r.png");
    const std::string before = read_text(dir / "l.png"), calib_before = read_text(calib);
    const std::string pair = (dir / "l.png").string() + " " + (dir / "r.png").string();
    expect_refused(run_cli("rectify " + pair + " --calibration " + calib + " --out-left " + (dir / "./l.png").string() +
                               " --out-right " + (dir / "b.png").string(), dir),
                   {"--out-left", "l.png"}, {dir / "b.png"});
    expect_refused(run_cli("stereo " + pair + " --calibration " + calib + " -o " + (dir / "d.pfm").string() + " --depth " + calib, dir),
                   {"--depth", "calib.json"}, {dir / "d.pfm"});
    expect_refused(run_cli(calibrate_args((dir / "l*.png").string(), (dir / "r*.png").string(), dir / "l.png"), dir),
                   {"-o", "l.png"}, {});
    EXPECT_EQ(read_text(dir / "l.png"), before);
    EXPECT_EQ(read_text(calib), calib_before);
}

namespace {

// The shared objects the dynamic loader opened for a run of `videt args` (LD_DEBUG=files, its
// log in dir/ld.*), one file name per line.
std::string libraries_loaded(const std::string& args, const fs::path& dir, CliResult& r) {
    const fs::path log_dir = dir / "ld";
    fs::remove_all(log_dir);
    fs::create_directories(log_dir);
    r = run_program("LD_DEBUG=files LD_DEBUG_OUTPUT=" + (log_dir / "ld").string() + " " + VIDET_CLI, args, dir);
    std::string loaded;
    for (const auto& entry : fs::directory_iterator(log_dir)) {
        std::istringstream lines(read_text(entry.path()));
        for (std::string line; std::getline(lines, line);)
            if (const auto at = line.find("file="); at != std::string::npos)
                loaded += line.substr(at + 5, line.find(' ', at) - at - 5) + "\n";
    }
    return loaded;
}

}  // namespace

// The command loads the OpenCV adapter (videt-opencv.so, and with it OpenCV's libraries) only
// for calibration, videos and cameras: every other command starts without them.
TEST(OpenCvAdapter, LoadsOnlyForCalibrationVideosAndCameras) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    write_png_pair(3, dir / "l.png", dir / "r.png");
    CliResult r;
    std::string loaded = libraries_loaded("stereo " + (dir / "l.png").string() + " " + (dir / "r.png").string() +
                                              " --max-disparity 31 -o " + (dir / "d.pfm").string(),
                                          dir, r);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(loaded.find("libstdc++"), std::string::npos) << "LD_DEBUG logged nothing:\n" << loaded;
    EXPECT_EQ(loaded.find("videt-opencv.so"), std::string::npos) << loaded;
    EXPECT_EQ(loaded.find("libopencv"), std::string::npos) << loaded;

    write_png_pair(3, dir / "l_0.png", dir / "r_0.png");
    loaded = libraries_loaded("run --simulated --seconds 0.2 --source pairs:" + (dir / "l_%d.png").string() + "," +
                                  (dir / "r_%d.png").string(),
                              dir, r);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(loaded.find("libopencv"), std::string::npos) << loaded;

    // A video: the adapter loads, and its own error names the file.
    loaded = libraries_loaded("run --simulated --seconds 1 --source sbs:" + (dir / "missing.avi").string(), dir, r);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("missing.avi: cannot open the video"), std::string::npos) << r.err;
    EXPECT_NE(loaded.find("videt-opencv.so"), std::string::npos) << loaded;
    EXPECT_NE(loaded.find("libopencv_videoio"), std::string::npos) << loaded;

    // 7 pairs: with the first 6 the left lens's fit folds back in the image's corner (refused).
    loaded = libraries_loaded(calibrate_args(kSample + "/left0[1-7].jpg", kSample + "/right0[1-7].jpg", dir / "c.json"), dir, r);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(loaded.find("libopencv_calib3d"), std::string::npos) << loaded;
}

// Without its adapter the command still runs everything else, and what needs the adapter is
// refused in one line naming the module's file, with nothing written.
TEST(OpenCvAdapter, AMissingOrBrokenModuleIsOneClearLine) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    write_text(dir / "not-a-module.so", "this is not an ELF file\n");
    write_png_pair(3, dir / "l.png", dir / "r.png");
    for (const fs::path& module : {dir / "missing.so", dir / "not-a-module.so"}) {
        SCOPED_TRACE(module.string());
        const std::string env = "VIDET_OPENCV_ADAPTER=" + module.string() + " " + VIDET_CLI;
        const fs::path out = dir / "c.json";
        CliResult r = run_program(env, calibrate_args(kSample + "/left*.jpg", kSample + "/right*.jpg", out), dir);
        expect_refused(r, {"the OpenCV adapter " + module.string() + " cannot be loaded"}, {out});
        r = run_program(env, "run --simulated --seconds 1 --source sbs:" + (dir / "v.avi").string(), dir);
        expect_refused(r, {"the OpenCV adapter " + module.string() + " cannot be loaded"}, {});
        r = run_program(env, "stereo " + (dir / "l.png").string() + " " + (dir / "r.png").string() +
                                 " --max-disparity 31 -o " + (dir / "d.pfm").string(), dir);
        EXPECT_EQ(r.exit_code, 0) << r.err;
    }
}
