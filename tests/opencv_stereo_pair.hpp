#pragma once
// A calibrated pair for the calibration tests, rectified by OpenCV's stereoRectify: two 640x480
// cameras with every term of the rational distortion model (tangential ones too), turned and
// offset 62 mm apart. `alpha` as stereoRectify's (0: only pixels both views see, 1: every one).
#include <opencv2/calib3d.hpp>

#include <array>

#include "videt/calibration/calibration.hpp"

namespace videt::test {

template <std::size_t N>
void copy_mat(const cv::Mat& m, std::array<double, N>& out) {
    for (std::size_t i = 0; i < N; ++i) out[i] = m.ptr<double>()[i];
}

inline calibration::StereoCalibration opencv_rectified_pair(double alpha = 0.0) {
    constexpr int kW = 640, kH = 480;
    cv::Mat k1 = (cv::Mat_<double>(3, 3) << 610, 0, 318, 0, 606, 244, 0, 0, 1);
    cv::Mat k2 = (cv::Mat_<double>(3, 3) << 598, 0, 330, 0, 601, 231, 0, 0, 1);
    cv::Mat d1 = (cv::Mat_<double>(1, 8) << -0.21, 0.09, 0.0012, -0.0008, -0.02, 0.03, 0.01, 0.004);
    cv::Mat d2 = (cv::Mat_<double>(1, 8) << -0.15, 0.05, -0.0006, 0.0011, 0.01, 0.02, -0.01, 0.002);
    cv::Mat r, rvec = (cv::Mat_<double>(3, 1) << 0.02, -0.04, 0.015);
    cv::Rodrigues(rvec, r);
    cv::Mat t = (cv::Mat_<double>(3, 1) << -62.0, 1.5, 2.0);
    cv::Mat r1, r2, p1, p2, q;
    cv::stereoRectify(k1, d1, k2, d2, cv::Size(kW, kH), r, t, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, alpha);
    calibration::StereoCalibration c;
    c.image_width = kW, c.image_height = kH;
    copy_mat(k1, c.left.camera_matrix), copy_mat(d1, c.left.distortion);
    copy_mat(k2, c.right.camera_matrix), copy_mat(d2, c.right.distortion);
    copy_mat(r, c.rotation), copy_mat(t, c.translation_mm);
    copy_mat(r1, c.rectify_left), copy_mat(r2, c.rectify_right);
    copy_mat(p1, c.projection_left), copy_mat(p2, c.projection_right), copy_mat(q, c.disparity_to_depth);
    return c;
}

}  // namespace videt::test
