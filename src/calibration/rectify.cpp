#include "videt/calibration/rectify.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <type_traits>

#include "calibration/distortion.hpp"
#include "videt/error.hpp"

namespace videt::calibration {
namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

RectifyMap undistort_rectify_map(const CameraModel& camera, const Mat3& rectify, const Mat34& projection, int width,
                                 int height) {
    using Eigen::Matrix3d;
    const Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rectify.data());
    Matrix3d p;
    p << projection[0], projection[1], projection[2], projection[4], projection[5], projection[6], projection[8],
        projection[9], projection[10];
    // A rectified pixel's ray in the camera frame: R^T · P⁻¹ · (u, v, 1).
    const Matrix3d back = r.transpose() * p.inverse();
    const Mat3& k = camera.camera_matrix;
    RectifyMap map;
    map.width = width;
    map.height = height;
    map.source_x.resize(static_cast<std::size_t>(width) * height);
    map.source_y.resize(map.source_x.size());
    for (int v = 0; v < height; ++v) {
        for (int u = 0; u < width; ++u) {
            const Eigen::Vector3d ray = back * Eigen::Vector3d(u, v, 1.0);
            const std::size_t i = static_cast<std::size_t>(v) * width + u;
            if (!(ray.z() > 0.0)) {  // behind the camera: no source pixel
                map.source_x[i] = map.source_y[i] = -1.0f;
                continue;
            }
            double xd, yd, radial;
            lens::distort(camera.distortion, ray.x() / ray.z(), ray.y() / ray.z(), xd, yd, radial);
            map.source_x[i] = static_cast<float>(k[0] * xd + k[1] * yd + k[2]);
            map.source_y[i] = static_cast<float>(k[4] * yd + k[5]);
        }
    }
    return map;
}

RemapTable::RemapTable(const RectifyMap& map, int source_width, int source_height)
    : width_(map.width), height_(map.height), source_width_(source_width), source_height_(source_height) {
    if (source_width < 2 || source_height < 2) throw Error("RemapTable: a source of at least 2x2 px");
    taps_.resize(static_cast<std::size_t>(width_) * height_);
    const double max_x = source_width - 1, max_y = source_height - 1;
    for (std::size_t i = 0; i < taps_.size(); ++i) {
        const double x = map.source_x[i], y = map.source_y[i];
        Tap& t = taps_[i];
        if (!(x >= 0.0 && y >= 0.0 && x <= max_x && y <= max_y)) {
            t = {0, 0, 0};  // sampled like any other, then blacked out
            outside_.push_back(static_cast<std::int32_t>(i));
            continue;
        }
        // The weights in 1/256 px, rounded; the top-left neighbour kept inside so that the
        // right and lower ones exist (a sample on the last column or row takes weight 256).
        const long fx = std::lround(x * 256.0), fy = std::lround(y * 256.0);
        long x0 = fx >> 8, y0 = fy >> 8;
        if (x0 > source_width - 2) x0 = source_width - 2;
        if (y0 > source_height - 2) y0 = source_height - 2;
        t.offset = static_cast<std::int32_t>(y0 * source_width + x0);
        t.wx = static_cast<std::uint16_t>(fx - x0 * 256);
        t.wy = static_cast<std::uint16_t>(fy - y0 * 256);
    }
}

double RemapTable::valid_share() const {
    return taps_.empty() ? 0.0 : double(taps_.size() - outside_.size()) / double(taps_.size());
}

void RemapTable::apply(const ImageU8& source, ImageU8& out, const std::string& what) const {
    if (source.width() != source_width_ || source.height() != source_height_)
        throw Error(what + ": a calibration for " + size_text(source_width_, source_height_) + " images, not " +
                    size_text(source.width(), source.height()));
    const int channels = source.channels();
    out.resize(width_, height_, channels);
    const std::uint8_t* src = source.data();
    std::uint8_t* dst = out.data();
    // 4 loads and 3 blends in 32-bit integers a value, no branch (the pixels outside the raw view
    // are blacked out after): 0.51 ms a 640x480 gray view here, 10% less than with a test for
    // them in the loop; a + (b − a)·w blends were 4% slower. `channels_of` is a constant for the
    // gray live path, so that its loop is compiled for one channel.
    auto remap = [&](auto channels_of) {
        const std::size_t c = channels_of, below = static_cast<std::size_t>(source_width_) * c;
        for (std::size_t i = 0; i < taps_.size(); ++i) {
            const Tap t = taps_[i];
            const std::uint8_t* p = src + static_cast<std::size_t>(t.offset) * c;
            const std::uint32_t ax = 256u - t.wx, ay = 256u - t.wy;
            for (std::size_t k = 0; k < c; ++k) {
                const std::uint32_t top = p[k] * ax + p[k + c] * t.wx;
                const std::uint32_t bottom = p[below + k] * ax + p[below + k + c] * t.wx;
                dst[i * c + k] = static_cast<std::uint8_t>((top * ay + bottom * t.wy + 32768u) >> 16);
            }
        }
        for (const std::int32_t i : outside_)
            for (std::size_t k = 0; k < c; ++k) dst[static_cast<std::size_t>(i) * c + k] = 0;
    };
    if (channels == 1) remap(std::integral_constant<std::size_t, 1>{});
    else remap(static_cast<std::size_t>(channels));
}

StereoRectifier::StereoRectifier(const StereoCalibration& c, std::string what) : what_(std::move(what)) {
    c.validate(what_);
    const int w = c.image_width, h = c.image_height;
    left_ = RemapTable(undistort_rectify_map(c.left, c.rectify_left, c.projection_left, w, h), w, h);
    right_ = RemapTable(undistort_rectify_map(c.right, c.rectify_right, c.projection_right, w, h), w, h);
}

void StereoRectifier::rectify(const ImageU8& left, const ImageU8& right, ImageU8& left_out, ImageU8& right_out) const {
    left_.apply(left, left_out, what_);
    right_.apply(right, right_out, what_);
}

}  // namespace videt::calibration
