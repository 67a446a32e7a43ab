// The core's rectification (calibration/rectify.hpp) against OpenCV's (initUndistortRectifyMap,
// remap), the calibration file's reader, and metric depth.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_runner.hpp"
#include "opencv_stereo_pair.hpp"
#include "scratch_dir.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/calibration/rectify.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

using namespace videt;
using namespace videt::calibration;
using videt::test::opencv_rectified_pair;

namespace {

constexpr int kW = 640, kH = 480;

cv::Mat to_mat(const Mat3& m) { return cv::Mat(3, 3, CV_64F, const_cast<double*>(m.data())).clone(); }

ImageU8 texture(int w, int h, int channels) {
    ImageU8 img(w, h, channels);
    std::mt19937 rng(5);
    for (std::size_t i = 0; i < img.size(); ++i) img.data()[i] = static_cast<std::uint8_t>(rng() & 0xFF);
    return img;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// read_calibration of `text` fails with one line naming the file and `needle`.
void expect_refused(const ScratchDir& dir, const std::string& text, const std::string& needle) {
    const std::string path = dir / "c.json";
    write_text(path, text);
    try {
        read_calibration(path);
        ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(needle), std::string::npos) << what << " (expected " << needle << ")";
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

}  // namespace

TEST(Rectify, EveryMapPointEqualsOpenCvsInitUndistortRectifyMap) {
    const StereoCalibration c = opencv_rectified_pair();
    for (int side = 0; side < 2; ++side) {
        const CameraModel& cam = side ? c.right : c.left;
        const RectifyMap ours = undistort_rectify_map(cam, side ? c.rectify_right : c.rectify_left,
                                                      side ? c.projection_right : c.projection_left, kW, kH);
        cv::Mat mx, my;
        cv::initUndistortRectifyMap(to_mat(cam.camera_matrix), cv::Mat(1, 8, CV_64F, const_cast<double*>(cam.distortion.data())),
                                    to_mat(side ? c.rectify_right : c.rectify_left),
                                    cv::Mat(3, 4, CV_64F, const_cast<double*>(side ? c.projection_right.data() : c.projection_left.data())),
                                    cv::Size(kW, kH), CV_32FC1, mx, my);
        double worst = 0;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * kW + x;
                worst = std::max({worst, double(std::abs(ours.source_x[i] - mx.at<float>(y, x))),
                                  double(std::abs(ours.source_y[i] - my.at<float>(y, x)))});
            }
        EXPECT_LT(worst, 2e-3) << (side ? "right" : "left");
    }
}

TEST(Rectify, FixedPointRemapEqualsOpenCvsBilinearRemapWithinOneGrayLevel) {
    const StereoCalibration c = opencv_rectified_pair();
    Mat34 wide = c.projection_left;  // a shorter focal length: the raw view's borders show, black around
    wide[0] *= 0.7, wide[5] *= 0.7;
    const RectifyMap map = undistort_rectify_map(c.left, c.rectify_left, wide, kW, kH);
    const RemapTable table(map, kW, kH);
    const ImageU8 src = texture(kW, kH, 1);
    ImageU8 ours;
    table.apply(src, ours, "test");
    const cv::Mat mx(kH, kW, CV_32F, const_cast<float*>(map.source_x.data())), my(kH, kW, CV_32F, const_cast<float*>(map.source_y.data()));
    cv::Mat theirs;
    // Float maps without interpolation tables: OpenCV's bilinear sample in 1/32 px.
    cv::remap(cv::Mat(kH, kW, CV_8U, const_cast<std::uint8_t*>(src.data())), theirs, mx, my, cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, 0);
    int worst = 0;
    std::int64_t compared = 0, outside = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const float sx = mx.at<float>(y, x), sy = my.at<float>(y, x);
            if (sx < 0 || sy < 0 || sx > kW - 1 || sy > kH - 1) {
                EXPECT_EQ(ours(x, y), 0);  // outside the raw view: black
                ++outside;
                continue;
            }
            // 1/32 px of the steepest slope of a random texture (255 a pixel) is 8 levels: compare
            // against the exact bilinear value instead, and with OpenCV's within its own rounding.
            const int x0 = std::min(static_cast<int>(sx), kW - 2), y0 = std::min(static_cast<int>(sy), kH - 2);
            const double fx = sx - x0, fy = sy - y0;
            const double exact = (src(x0, y0) * (1 - fx) + src(x0 + 1, y0) * fx) * (1 - fy) +
                                 (src(x0, y0 + 1) * (1 - fx) + src(x0 + 1, y0 + 1) * fx) * fy;
            worst = std::max(worst, static_cast<int>(std::abs(ours(x, y) - exact) + 0.5 - 1e-9));
            EXPECT_LE(std::abs(ours(x, y) - theirs.at<std::uint8_t>(y, x)), 9) << x << "," << y;
            ++compared;
        }
    EXPECT_LE(worst, 1);
    EXPECT_GT(compared, kW * kH / 2);
    EXPECT_GT(outside, kW * kH / 20);
    EXPECT_NEAR(table.valid_share(), double(compared) / (kW * kH), 1e-9);
}

TEST(Rectify, ColourViewsAreRemappedChannelByChannelAsGrayOnes) {
    const StereoCalibration c = opencv_rectified_pair();
    const StereoRectifier rectifier(c, "c.json");
    const ImageU8 rgb = texture(kW, kH, 3);
    ImageU8 out_l, out_r;
    rectifier.rectify(rgb, rgb, out_l, out_r);
    ASSERT_EQ(out_l.channels(), 3);
    for (int k = 0; k < 3; ++k) {
        ImageU8 plane(kW, kH), plane_out;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) plane(x, y) = rgb(x, y, k);
        rectifier.right_table().apply(plane, plane_out, "c.json");
        for (int y = 0; y < kH; y += 3)
            for (int x = 0; x < kW; x += 3) ASSERT_EQ(out_r(x, y, k), plane_out(x, y)) << x << "," << y << "," << k;
    }
}

TEST(Rectify, RemappingAFrameReusesTheOutputsStorage) {
    const StereoRectifier rectifier(opencv_rectified_pair(), "c.json");
    const ImageU8 a = texture(kW, kH, 1), b = texture(kW, kH, 1);
    ImageU8 l, r;
    rectifier.rectify(a, b, l, r);
    const std::uint8_t *pl = l.data(), *pr = r.data();
    rectifier.rectify(b, a, l, r);
    EXPECT_EQ(l.data(), pl);
    EXPECT_EQ(r.data(), pr);
    try {
        rectifier.rectify(texture(320, 240, 1), b, l, r);
        ADD_FAILURE() << "a 320x240 view was rectified with a 640x480 calibration";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "c.json: a calibration for 640x480 images, not 320x240");
    }
}

TEST(Rectify, TheCalibrationFileRoundTripsAndItsErrorsNameTheFileAndKey) {
    const ScratchDir dir;
    const StereoCalibration c = opencv_rectified_pair();
    write_calibration(dir / "ok.json", c);
    const StereoCalibration back = read_calibration(dir / "ok.json");
    EXPECT_EQ(back.left.camera_matrix, c.left.camera_matrix);
    EXPECT_EQ(back.right.distortion, c.right.distortion);
    EXPECT_EQ(back.projection_right, c.projection_right);
    EXPECT_EQ(back.rectify_left, c.rectify_left);
    EXPECT_NEAR(back.baseline_mm(), std::sqrt(62.0 * 62.0 + 1.5 * 1.5 + 2.0 * 2.0), 1e-6);

    nlohmann::json good;
    std::ifstream(dir / "ok.json") >> good;
    auto with = [&](const std::function<void(nlohmann::json&)>& change) {
        nlohmann::json j = good;
        change(j);
        return j.dump(2);
    };
    using J = nlohmann::json;
    expect_refused(dir, "{ not json", "not valid JSON");
    expect_refused(dir, "[]", "expected a JSON object");
    expect_refused(dir, with([](J& j) { j["format"] = "something-else"; }), "format: not a videt stereo calibration");
    expect_refused(dir, with([](J& j) { j.erase("image_width"); }), "image_width: missing");
    expect_refused(dir, with([](J& j) { j["image_width"] = 0; }), "image_width: must be in [2, 16384]");
    expect_refused(dir, with([](J& j) { j["image_width"] = 16384, j["image_height"] = 16384; }),
                   "image_width: 16384x16384 px is more than the stereo matcher takes");
    std::string overflow = with([](J& j) { j["left"]["distortion"][0] = 12345.5; });
    overflow.replace(overflow.find("12345.5"), 7, "1e999");
    expect_refused(dir, overflow, "left.distortion[0]: number overflow");
    expect_refused(dir, with([](J& j) { j["left"]["distortion"][0] = nullptr; }), "left.distortion[0]: expected a number");
    expect_refused(dir, with([](J& j) { j["T"] = J::array({1, 2}); }), "T: expected 3 numbers (got 2)");
    expect_refused(dir, with([](J& j) { j["right"]["camera_matrix"][0][0] = -1.0; }), "right.camera_matrix: focal lengths must be positive");
    expect_refused(dir, with([](J& j) { j["rectification"]["P2"][0][3] = 5.0; }), "rectification.P2: the right camera must be to the right");
    expect_refused(dir, with([](J& j) { j["rectification"].erase("Q"); }), "rectification.Q: missing");
}

TEST(Rectify, DepthIsFocalLengthTimesBaselineOverDisparity) {
    StereoCalibration c = opencv_rectified_pair();
    ImageF32 d(4, 1), z;
    d(0, 0) = 10.0f, d(1, 0) = 40.0f, d(2, 0) = INFINITY, d(3, 0) = 0.0f;
    depth_from_disparity(d, c, z);
    const double fb = c.focal_px() * c.baseline_mm();
    EXPECT_NEAR(z(0, 0), fb / 10.0, 1e-3 * fb / 10.0);
    EXPECT_NEAR(z(1, 0), fb / 40.0, 1e-3 * fb / 40.0);
    EXPECT_TRUE(std::isinf(z(2, 0)));
    EXPECT_TRUE(std::isinf(z(3, 0)));
}

// `videt rectify` on the bundled sample's JPEGs as they are: the same rectified views, byte for
// byte, as from PNGs of the pixels the core decodes (which equal cv::imread's:
// test_image_io_opencv.cpp).
TEST(Rectify, TheCommandRectifiesTheSamplesJpegsAsThePngsOfTheirPixels) {
    const ScratchDir dir;
    const std::string sample = std::string(VIDET_DATA_DIR) + "/calibration/opencv-stereo-sample";
    const std::string calibration = std::string(VIDET_SOURCE_DIR) + "/fuzz/seeds/calibration/opencv-sample.json";
    write_png(dir / "left.png", read_image8(sample + "/left03.jpg"));
    write_png(dir / "right.png", read_image8(sample + "/right03.jpg"));
    const auto rectify = [&](const std::string& left, const std::string& right, const std::string& tag) {
        return videt::test::run_cli("rectify " + left + " " + right + " --calibration " + calibration + " --out-left " +
                                        (dir / (tag + "_l.png")) + " --out-right " + (dir / (tag + "_r.png")),
                                    dir.path());
    };
    const auto from_jpeg = rectify(sample + "/left03.jpg", sample + "/right03.jpg", "jpeg");
    ASSERT_EQ(from_jpeg.exit_code, 0) << from_jpeg.err;
    const auto from_png = rectify(dir / "left.png", dir / "right.png", "png");
    ASSERT_EQ(from_png.exit_code, 0) << from_png.err;
    for (const char* side : {"_l.png", "_r.png"}) {
        const ImageU8 a = read_image8(dir / (std::string("jpeg") + side)), b = read_image8(dir / (std::string("png") + side));
        EXPECT_EQ(a.width(), 640) << side;
        EXPECT_EQ(a, b) << side;
    }
}

