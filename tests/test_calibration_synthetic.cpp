// `videt calibrate`, `videt stereo --calibration --depth` against exact ground truth: two known
// cameras that are not rectified (turned, their own principal points and lens distortion) view
// a chessboard in 18 poses and a scene of textured planes (tests/calibration_scene.hpp).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calibration_scene.hpp"
#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/eval/middlebury.hpp"
#include "videt/image_io.hpp"

using namespace videt;
using namespace videt::test;
namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 640, kHeight = 480, kColumns = 9, kRows = 6;
constexpr double kFocalPx = 700.0, kBaselineMm = 60.0, kSquareMm = 30.0;
const Eigen::Vector3d kHalfTurn(0.015, 0.03, 0.01);  // each camera's turn from the rectified axes, rad

TrueCamera left_camera() {
    TrueCamera c;
    c.f = kFocalPx, c.cx = 326, c.cy = 236;
    c.distortion = {-0.12, 0.05, 0, 0, 0, 0, 0, 0};
    c.turn = exp_rotation(kHalfTurn);
    return c;
}

TrueCamera right_camera() {
    TrueCamera c;
    c.f = kFocalPx, c.cx = 312, c.cy = 247;
    c.distortion = {-0.08, 0.02, 0, 0, 0, 0, 0, 0};
    c.turn = exp_rotation(-kHalfTurn);
    c.centre = Eigen::Vector3d(kBaselineMm, 0, 0);
    return c;
}

// Every inner corner at least 25 px inside both views.
bool board_fits(const BoardPose& pose) {
    for (const TrueCamera& cam : {left_camera(), right_camera()})
        for (int i = -1; i <= kRows; i += kRows + 1)
            for (int j = -1; j <= kColumns; j += kColumns + 1) {
                double u, v;
                if (!project(cam, board_point(pose, j * kSquareMm, i * kSquareMm), u, v)) return false;
                if (u < 25 || v < 25 || u > kWidth - 25 || v > kHeight - 25) return false;
            }
    return true;
}

// 18 poses over the image (a 3 x 3 grid of places, each tilted two ways), drawn in toward the
// centre until the whole board is in both views.
std::vector<BoardPose> board_poses() {
    std::vector<BoardPose> poses;
    for (int k = 0; k < 18; ++k) {
        const int place = k % 9, tilt = k / 9;
        const double tu = 0.2 + 0.3 * (place % 3), tv = 0.22 + 0.28 * (place / 3);
        const double z = 600 + 90 * ((place + tilt) % 3);
        const double sign = tilt ? 1 : -1;
        const Eigen::Matrix3d turn = (Eigen::AngleAxisd(sign * 0.4, Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(-sign * 0.35 + 0.05 * (place % 3 - 1), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(0.12 * (place % 3 - 1), Eigen::Vector3d::UnitZ()))
                                         .toRotationMatrix();
        const Eigen::Vector3d half(4 * kSquareMm, 2.5 * kSquareMm, 0);
        for (double pull = 1.0; pull > 0.05; pull *= 0.9) {
            const double u = kWidth / 2.0 + pull * (tu - 0.5) * kWidth, v = kHeight / 2.0 + pull * (tv - 0.5) * kHeight;
            const Eigen::Vector3d centre((u - 320) / kFocalPx * z, (v - 240) / kFocalPx * z, z);
            BoardPose pose{turn, centre - turn * half};
            if (board_fits(pose)) {
                poses.push_back(pose);
                break;
            }
        }
    }
    return poses;
}

void write_board_views(const fs::path& dir) {
    const RayGrid left(left_camera(), kWidth, kHeight), right(right_camera(), kWidth, kHeight);
    const std::vector<BoardPose> poses = board_poses();
    ASSERT_EQ(poses.size(), 18u);
    for (std::size_t k = 0; k < poses.size(); ++k) {
        auto shade = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
            return board_gray(poses[k], kColumns, kRows, kSquareMm, o, d);
        };
        char name[32];
        std::snprintf(name, sizeof name, "left_%02zu.png", k);
        write_png((dir / name).string(), left.render(shade));
        std::snprintf(name, sizeof name, "right_%02zu.png", k);
        write_png((dir / name).string(), right.render(shade));
    }
}

// Renders the boards and runs `videt calibrate` on them into dir/calib.json; its --json summary.
nlohmann::json calibrate(const fs::path& dir) {
    fs::create_directories(dir / "boards");
    write_board_views(dir / "boards");
    const CliResult r = run_cli("calibrate --board 9x6 --square-mm 30 --left '" + (dir / "boards/left_*.png").string() +
                                    "' --right '" + (dir / "boards/right_*.png").string() + "' -o " +
                                    (dir / "calib.json").string() + " --json",
                                dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

// The textured scene: a back wall at 1600 mm and two boxes' faces nearer.
const std::vector<ScenePlane> kScene = {
    {1600, -1e9, 1e9, -1e9, 1e9, 11},
    {1000, -380, -60, -260, 90, 23},
    {1250, 90, 430, -110, 250, 37},
};
constexpr double kWallMm = 1600;

// The rectified pinhole pair of a calibration, at the true baseline: the scene rendered
// "already rectified", and its exact disparity (+inf in a 12 px border, left unscored).
struct RectifiedTruth {
    ImageU8 left, right;
    ImageF32 disparity, wall;  // wall: 1 where only the back wall is within 12 px
};

RectifiedTruth render_rectified(const calibration::StereoCalibration& c) {
    TrueCamera l, r;
    l.f = r.f = c.focal_px();
    l.cx = c.projection_left[2], r.cx = c.projection_right[2];
    l.cy = r.cy = c.projection_left[6];
    r.centre = Eigen::Vector3d(kBaselineMm, 0, 0);
    const auto shade = [](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return scene_gray(kScene, o, d); };
    RectifiedTruth t{RayGrid(l, kWidth, kHeight).render(shade), RayGrid(r, kWidth, kHeight).render(shade),
                     ImageF32(kWidth, kHeight, 1, INFINITY), ImageF32(kWidth, kHeight, 1, 0.0f)};
    ImageF32 z(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            double hx, hy;
            const int k = hit_plane(kScene, Eigen::Vector3d::Zero(), Eigen::Vector3d((x - l.cx) / l.f, (y - l.cy) / l.f, 1), hx, hy);
            z(x, y) = static_cast<float>(kScene[k].z_mm);
        }
    constexpr int kBorder = 12;
    for (int y = kBorder; y < kHeight - kBorder; ++y)
        for (int x = kBorder; x < kWidth - kBorder; ++x) {
            t.disparity(x, y) = static_cast<float>(l.f * kBaselineMm / z(x, y));
            bool wall = true;
            for (int dy = -kBorder; dy <= kBorder && wall; dy += 4)
                for (int dx = -kBorder; dx <= kBorder && wall; dx += 4) wall = z(x + dx, y + dy) == kWallMm;
            t.wall(x, y) = wall ? 1.0f : 0.0f;
        }
    return t;
}

// The scene as the raw (turned, distorting) cameras see it: dir/raw_left.png, dir/raw_right.png.
void write_raw_scene(const fs::path& dir) {
    const auto shade = [](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return scene_gray(kScene, o, d); };
    write_png((dir / "raw_left.png").string(), RayGrid(left_camera(), kWidth, kHeight).render(shade));
    write_png((dir / "raw_right.png").string(), RayGrid(right_camera(), kWidth, kHeight).render(shade));
}

double bad_1px_percent(const ImageF32& estimate, const ImageF32& truth) {
    const eval::GroundTruth gt = eval::make_ground_truth(truth, "synthetic truth", {});
    return eval::evaluate_disparity(estimate, gt, "estimate").front().bad_percent[1];
}

}  // namespace

// One test, one calibration: rendering the 36 board views and calibrating on them is most of its
// time (about 130 s under the sanitizers), so the checks of what the calibration gives follow on
// the same one.
TEST(CalibrationSynthetic, CalibrationRecoversFocalAndBaselineAndRectifiesTheRawPairToMatchAndGiveTheWallsDepth) {
    const ScratchDir scratch;
    const fs::path& dir = scratch.path();
    // The focal length and the baseline within half a percent.
    const nlohmann::json j = calibrate(dir);
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["views_used"], 18);
    EXPECT_LT(j["rms_px"].get<double>(), 0.2);
    const calibration::StereoCalibration c = calibration::read_calibration(scratch / "calib.json");
    const double focal = c.left.camera_matrix[0], baseline = c.baseline_mm();
    std::printf("focal %.3f px (true %.1f, %+.3f%%), baseline %.3f mm (true %.1f, %+.3f%%), rms %.4f px, rectified rows %.4f px\n",
                focal, kFocalPx, 100 * (focal / kFocalPx - 1), baseline, kBaselineMm, 100 * (baseline / kBaselineMm - 1),
                c.rms_px, c.rectified_row_offset_px);
    EXPECT_NEAR(focal, kFocalPx, 0.005 * kFocalPx);
    EXPECT_NEAR(c.right.camera_matrix[0], kFocalPx, 0.005 * kFocalPx);
    EXPECT_NEAR(baseline, kBaselineMm, 0.005 * kBaselineMm);
    EXPECT_NEAR(j["baseline_mm"].get<double>(), baseline, 1e-9);
    EXPECT_NEAR(j["focal_px"].get<double>(), c.focal_px(), 1e-9);

    // The raw pair rectified: matched like the pair rendered rectified, and the wall's depth.
    write_raw_scene(dir);
    const RectifiedTruth truth = render_rectified(c);
    write_png(scratch / "rect_left.png", truth.left);
    write_png(scratch / "rect_right.png", truth.right);

    // VSA after rectification: within 1 point of bad > 1 px of the pair rendered rectified.
    CliResult r = run_cli("stereo " + scratch / "raw_left.png" + " " + scratch / "raw_right.png" + " --calibration " +
                              scratch / "calib.json" + " -o " + scratch / "raw.pfm" + " --depth " + scratch / "z.pfm",
                          dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_cli("stereo " + scratch / "rect_left.png" + " " + scratch / "rect_right.png" + " -o " + scratch / "rect.pfm", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double bad_raw = bad_1px_percent(read_pfm(scratch / "raw.pfm"), truth.disparity);
    const double bad_rect = bad_1px_percent(read_pfm(scratch / "rect.pfm"), truth.disparity);
    std::printf("bad > 1 px: raw pair rectified by videt %.2f%%, pair rendered rectified %.2f%%\n", bad_raw, bad_rect);
    EXPECT_LT(bad_rect, 25.0);  // the scene is one the VSA matches
    EXPECT_NEAR(bad_raw, bad_rect, 1.0);
    // Unrectified, the same pair is far worse: the rectification is what the score measures.
    r = run_cli("stereo " + scratch / "raw_left.png" + " " + scratch / "raw_right.png" + " -o " + scratch / "unrect.pfm", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(bad_1px_percent(read_pfm(scratch / "unrect.pfm"), truth.disparity), bad_rect + 10.0);

    // Metric depth (Z = f B / d) of the back wall, beyond the columns the left view alone sees.
    const ImageF32 depth = read_pfm(scratch / "z.pfm");
    std::vector<float> wall;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 80; x < kWidth; ++x)
            if (truth.wall(x, y) == 1.0f && std::isfinite(depth(x, y))) wall.push_back(depth(x, y));
    ASSERT_GT(wall.size(), 30000u);
    // The mean, not the median: disparities come in quarter pixels, and on this flat wall nearly
    // all of them take one of two values, so the median jumps by a whole quarter (1% of the depth)
    // when their counts swap. Measured: mean -0.73% with the default truncation, which pulls the
    // sub-pixel fit toward whole pixels (docs/stereo.md); about -0.3% with plain SAD.
    double sum = 0;
    for (const float z : wall) sum += z;
    const double mean = sum / static_cast<double>(wall.size());
    std::printf("wall at %.0f mm: mean depth %.1f mm (%+.3f%%) over %zu px\n", kWallMm, mean, 100 * (mean / kWallMm - 1),
                wall.size());
    EXPECT_NEAR(mean, kWallMm, 0.01 * kWallMm);
}
