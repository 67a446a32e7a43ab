// The calibration's sense checks (calibration.hpp): calibrations OpenCV makes pass, and each
// value that would make a rectification silently useless (issue 29's cases: R1 all zeros or
// singular, R, T or Q zero, a focal length of 1e±300, k1 of ±1e300, and the other keys) is
// refused in one line naming the file and the key. And the disparity range from a depth.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "opencv_stereo_pair.hpp"
#include "scratch_dir.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/calibration/rectify.hpp"
#include "videt/error.hpp"

using namespace videt;
using namespace videt::calibration;
using videt::test::opencv_rectified_pair;

namespace {

// OpenCV's sample calibration as `videt calibrate` wrote it (the fuzz target's seed).
const std::string kSampleCalibration = std::string(VIDET_SOURCE_DIR) + "/fuzz/seeds/calibration/opencv-sample.json";

// validate() refuses c with one line "what: KEY: ..." holding `needle`.
void expect_refused(const StereoCalibration& c, const std::string& key, const std::string& needle) {
    try {
        c.validate("c.json");
        ADD_FAILURE() << "accepted: " << key << ": " << needle;
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("c.json: " + key + ": ", 0), 0u) << what << " (expected the key " << key << ")";
        EXPECT_NE(what.find(needle), std::string::npos) << what << " (expected " << needle << ")";
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

StereoCalibration changed(const std::function<void(StereoCalibration&)>& change) {
    StereoCalibration c = opencv_rectified_pair();
    change(c);
    return c;
}

Mat3 rotation_about_x(double rad) { return {1, 0, 0, 0, std::cos(rad), -std::sin(rad), 0, std::sin(rad), std::cos(rad)}; }

Mat3 times(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    return c;
}

}  // namespace

TEST(CalibrationChecks, CalibrationsOpenCvMakesPass) {
    EXPECT_NO_THROW(opencv_rectified_pair(0.0).validate("alpha 0"));
    EXPECT_NO_THROW(opencv_rectified_pair(1.0).validate("alpha 1"));
    const StereoCalibration sample = read_calibration(kSampleCalibration);
    EXPECT_NEAR(sample.focal_px(), 510.06, 0.01);
    // A lens without distortion, and one whose k1 puts the fold just outside the image.
    EXPECT_NO_THROW(changed([](StereoCalibration& c) { c.left.distortion = {}; }).validate("none"));
    EXPECT_NO_THROW(changed([](StereoCalibration& c) { c.left.distortion = {-0.3, 0, 0, 0, 0, 0, 0, 0}; }).validate("k1"));
}

// Issue 29, point 10: each of these ran with exit 0 and wrote a useless rectification.
TEST(CalibrationChecks, TheValuesThatMadeAUselessRectificationAreRefusedNamingTheKey) {
    expect_refused(changed([](StereoCalibration& c) { c.rectify_left = {}; }), "rectification.R1", "not a rotation");
    expect_refused(changed([](StereoCalibration& c) {
                       for (int j = 0; j < 3; ++j) c.rectify_left[3 + j] = c.rectify_left[j];  // two equal rows
                   }),
                   "rectification.R1", "not a rotation");
    expect_refused(changed([](StereoCalibration& c) { c.rotation = {}; }), "R", "not a rotation");
    expect_refused(changed([](StereoCalibration& c) { c.translation_mm = {}; }), "T", "|T| 0 mm is not a baseline");
    expect_refused(changed([](StereoCalibration& c) { c.disparity_to_depth = {}; }), "rectification.Q",
                   "Q[0][0] is 0, not 1 as P1 and P2 give");
    for (const double f : {1e300, 1e-300}) {
        SCOPED_TRACE(f);
        expect_refused(changed([f](StereoCalibration& c) { c.left.camera_matrix[0] = c.left.camera_matrix[4] = f; }),
                       "left.camera_matrix", f > 1 ? "fx 1e+300 px gives a field of view of 3.667e-296°" : "fx 1e-300 px gives a field of view of 180°");
        expect_refused(changed([f](StereoCalibration& c) {
                           for (Mat34* p : {&c.projection_left, &c.projection_right}) (*p)[0] = (*p)[5] = f;
                       }),
                       "rectification.P1", "gives a field of view of");
    }
    expect_refused(changed([](StereoCalibration& c) { c.left.distortion[0] = 1e300; }), "left.distortion",
                   "the distortion scales the image's border by");
    expect_refused(changed([](StereoCalibration& c) { c.right.distortion[0] = -1e300; }), "right.distortion",
                   "not invertible over the image");
}

TEST(CalibrationChecks, EveryOtherSenseCheckNamesItsKey) {
    // Rotations: a reflection (det −1), a rotation that is not this pair's.
    expect_refused(changed([](StereoCalibration& c) {
                       for (int j = 0; j < 3; ++j) c.rotation[6 + j] = -c.rotation[6 + j];
                   }),
                   "R", "its determinant is -1");
    expect_refused(changed([](StereoCalibration& c) { c.rectify_right = c.rectify_left; }), "rectification.R2",
                   "the rectification is not of this R");
    // Both rectified views turned 60° up about the baseline: consistent, and looking at nothing.
    expect_refused(changed([](StereoCalibration& c) {
                       c.rectify_left = times(rotation_about_x(1.05), c.rectify_left);
                       c.rectify_right = times(rotation_about_x(1.05), c.rectify_right);
                   }),
                   "rectification.R1", "the rectified view sees the raw image in 6.445% of its area (at least 20%)");
    // T: in metres instead of mm; another direction than R2 gives.
    expect_refused(changed([](StereoCalibration& c) {
                       for (double& t : c.translation_mm) t *= 1e-3;
                   }),
                   "T", "|T| 0.06205 mm is not a baseline: 0.1 mm to 100 m");
    expect_refused(changed([](StereoCalibration& c) { std::swap(c.translation_mm[0], c.translation_mm[2]); }),
                   "rectification.R2", "is not along the rectified -x axis");
    // Camera matrices.
    expect_refused(changed([](StereoCalibration& c) { c.right.camera_matrix[2] = 2000; }), "right.camera_matrix",
                   "principal point (2000, 231) px outside the 640x480 image");
    expect_refused(changed([](StereoCalibration& c) { c.left.camera_matrix[8] = 2; }), "left.camera_matrix",
                   "not a camera matrix [fx s cx; 0 fy cy; 0 0 1]");
    expect_refused(changed([](StereoCalibration& c) { c.left.camera_matrix[4] *= 3; }), "left.camera_matrix",
                   "pixels' aspect fy/fx 2.98");
    expect_refused(changed([](StereoCalibration& c) { c.left.camera_matrix[1] = 200; }), "left.camera_matrix", "skew 200 px");
    // A lens that folds inside the image, and ones that squeeze more than 4 times: at the
    // border, or still inside the image 4 times the corner's distance off axis.
    expect_refused(changed([](StereoCalibration& c) { c.left.distortion = {-0.6, 0, 0, 0, 0, 0, 0, 0}; }), "left.distortion",
                   "not invertible over the image: the distortion folds back at");
    expect_refused(changed([](StereoCalibration& c) { c.left.distortion = {4, 0, 0, 0, 0, 20, 0, 0}; }), "left.distortion",
                   "the distortion scales the image's border by 0.2061 (at most 4 either way)");
    expect_refused(changed([](StereoCalibration& c) { c.left.distortion = {9, 0, 0, 0, 0, 50, 0, 0}; }), "left.distortion",
                   "the lens squeezes the image: a ray");
    // A tangential term alone folds the map sideways, the distorted radius still growing.
    expect_refused(changed([](StereoCalibration& c) { c.left.distortion = {0, 0, 0.2, 0, 0, 0, 0, 0}; }), "left.distortion",
                   "not invertible over the image: the distortion folds back at");
    // P1, P2: not rectified, rows that do not correspond, a baseline other than |T|.
    expect_refused(changed([](StereoCalibration& c) { c.projection_left[1] = 3; }), "rectification.P1", "not a rectified camera");
    expect_refused(changed([](StereoCalibration& c) { c.projection_right[10] = 2; }), "rectification.P2", "not a rectified camera");
    expect_refused(changed([](StereoCalibration& c) { c.projection_left[3] = -100; }), "rectification.P1",
                   "P1[0][3] must be 0 (the left camera at the origin)");
    expect_refused(changed([](StereoCalibration& c) { c.projection_right[6] += 4; }), "rectification.P2",
                   "the rectified rows do not correspond");
    expect_refused(changed([](StereoCalibration& c) { c.projection_right[3] *= 1.1; }), "rectification.P2",
                   "is not |T| =");
    expect_refused(changed([](StereoCalibration& c) { c.projection_left[2] = 5000; }), "rectification.P1",
                   "more than half the image outside it");
    // Q: one entry off.
    expect_refused(changed([](StereoCalibration& c) { c.disparity_to_depth[14] *= 2; }), "rectification.Q", "Q[3][2] is");
}

// The tolerance of the rotation check (kRotationTolerance = 1e-4): a rotation rounded to 6
// decimals passes, one scaled by 2e-4 does not.
TEST(CalibrationChecks, RotationsAreCheckedToTheStatedTolerance) {
    StereoCalibration c = opencv_rectified_pair();
    for (double& x : c.rotation) x = std::round(x * 1e6) / 1e6;
    EXPECT_NO_THROW(c.validate("rounded"));
    c = opencv_rectified_pair();
    for (double& x : c.rectify_left) x *= 1.0 + 0.3 * kRotationTolerance;  // R^T R off by 0.6e-4, det by 0.9e-4
    EXPECT_NO_THROW(c.validate("within"));
    c = opencv_rectified_pair();
    for (double& x : c.rectify_left) x *= 1.0 + kRotationTolerance;  // off by 2e-4
    expect_refused(c, "rectification.R1", "R^T R differs from the identity by 0.0002");
}

// The reader runs the same checks: one line naming the file and the key, for a file that reads.
TEST(CalibrationChecks, TheReaderRefusesAFileThatFailsNamingTheFileAndKey) {
    const ScratchDir dir;
    nlohmann::json j;
    std::ifstream(kSampleCalibration) >> j;
    j["rectification"]["R1"] = nlohmann::json::array({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
    const std::string path = dir / "zero-r1.json";
    std::ofstream(path) << j.dump(2);
    try {
        read_calibration(path);
        ADD_FAILURE() << "R1 all zeros was read";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), (path + ": rectification.R1: not a rotation: R^T R differs from the identity by 1 (at most 0.0001)").c_str());
    }
    // And no rectifier is built from a calibration that fails.
    StereoCalibration bad = opencv_rectified_pair();
    bad.disparity_to_depth = {};
    EXPECT_THROW(StereoRectifier(bad, "bad.json"), Error);
}

// --nearest-mm's arithmetic: max_disparity = ⌈f·B / Z + (cx1 − cx2)⌉ + 1, f and B from the
// file's P1 and P2 by hand.
TEST(CalibrationChecks, TheSearchRangeForANearestDepthIsItsDisparityRoundedUpPlusOne) {
    nlohmann::json j;
    std::ifstream(kSampleCalibration) >> j;
    const double f = j["rectification"]["P1"][0][0].get<double>();
    const double b = -j["rectification"]["P2"][0][3].get<double>() / j["rectification"]["P2"][0][0].get<double>();
    EXPECT_NEAR(f * b, 42628.93, 0.01);
    const StereoCalibration c = read_calibration(kSampleCalibration);
    EXPECT_EQ(c.max_disparity_for_depth(300, "--nearest-mm"), 144);  // 42628.93 / 300 = 142.10 px
    EXPECT_EQ(c.max_disparity_for_depth(500, "--nearest-mm"), 87);   // 85.26 px
    EXPECT_EQ(c.max_disparity_for_depth(1000, "--nearest-mm"), 44);  // 42.63 px
    for (const double z : {150.0, 200.0, 300.0, 676.0, 2000.0})
        EXPECT_EQ(c.max_disparity_for_depth(z, "--nearest-mm"), static_cast<long long>(std::ceil(f * b / z)) + 1) << z;
    EXPECT_NEAR(c.depth_at_disparity_mm(63), f * b / 63, 1e-9);
    // A rectification with disparity at infinity (cx1 − cx2 = 6 px) adds it.
    StereoCalibration offset = c;
    offset.projection_right[2] -= 6;
    EXPECT_EQ(offset.max_disparity_for_depth(300, "--nearest-mm"), 150);
    for (const double z : {0.0, -5.0, double(NAN), double(INFINITY)}) EXPECT_THROW(c.max_disparity_for_depth(z, "--nearest-mm"), Error) << z;
}
