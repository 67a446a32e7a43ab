#pragma once
// Exact synthetic views for the calibration tests: two known cameras that are not rectified
// (each turned its own way, its own principal point and lens distortion, OpenCV's rational
// model), a chessboard in any pose, and a scene of textured fronto-parallel planes — rendered by
// casting rays through every camera pixel (3 x 3 samples a pixel).
//
// The world frame is the pair's true rectified frame: the left camera at the origin turned by
// exp(w), the right camera at (baseline, 0, 0) turned by exp(−w), so that rectification (half the
// relative turn each, then the baseline onto x) brings both back to the world axes. A plane at
// world Z has depth Z in the rectified frame and disparity f·B / Z in the rectified images.
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "videt/image.hpp"

namespace videt::test {

struct TrueCamera {
    double f = 700, cx = 320, cy = 240;
    std::array<double, 8> distortion{};  // k1 k2 p1 p2 k3 k4 k5 k6
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();  // world → camera axes
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // in the world, mm
};

inline Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& w) {
    const double a = w.norm();
    return a == 0.0 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

inline void distort_point(const std::array<double, 8>& k, double x, double y, double& xd, double& yd) {
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double radial = (1 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1 + k[5] * r2 + k[6] * r4 + k[7] * r6);
    xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
    yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
}

// World point → pixel; false behind the camera.
inline bool project(const TrueCamera& c, const Eigen::Vector3d& p, double& u, double& v) {
    const Eigen::Vector3d q = c.turn * (p - c.centre);
    if (q.z() <= 0) return false;
    double xd, yd;
    distort_point(c.distortion, q.x() / q.z(), q.y() / q.z(), xd, yd);
    u = c.f * xd + c.cx;
    v = c.f * yd + c.cy;
    return true;
}

// The world direction of every sample of a camera: 3 x 3 samples a pixel, row-major, found by
// inverting the distortion (fixed-point iterations, converged for the moderate lenses used).
class RayGrid {
public:
    static constexpr int kSamples = 3;
    RayGrid(const TrueCamera& c, int width, int height) : camera_(c), width_(width), height_(height) {
        const int sw = width * kSamples, sh = height * kSamples;
        dirs_.resize(static_cast<std::size_t>(sw) * sh * 3);
        const Eigen::Matrix3d back = c.turn.transpose();
        for (int j = 0; j < sh; ++j)
            for (int i = 0; i < sw; ++i) {
                const double u = (i + 0.5) / kSamples - 0.5, v = (j + 0.5) / kSamples - 0.5;
                const double xd = (u - c.cx) / c.f, yd = (v - c.cy) / c.f;
                double x = xd, y = yd;
                for (int it = 0; it < 12; ++it) {  // x ← x + (target − distort(x))
                    double ex, ey;
                    distort_point(c.distortion, x, y, ex, ey);
                    x += xd - ex;
                    y += yd - ey;
                }
                const Eigen::Vector3d d = back * Eigen::Vector3d(x, y, 1.0);
                float* o = &dirs_[(static_cast<std::size_t>(j) * sw + i) * 3];
                o[0] = static_cast<float>(d.x()), o[1] = static_cast<float>(d.y()), o[2] = static_cast<float>(d.z());
            }
    }
    // Renders a width x height gray view: shade(origin, direction) → gray level (0..255) per
    // sample, averaged over the pixel's samples.
    template <typename Shade>
    ImageU8 render(Shade&& shade) const {
        ImageU8 out(width_, height_);
        const int sw = width_ * kSamples;
        for (int y = 0; y < height_; ++y)
            for (int x = 0; x < width_; ++x) {
                double sum = 0;
                for (int j = 0; j < kSamples; ++j)
                    for (int i = 0; i < kSamples; ++i) {
                        const float* d = &dirs_[(static_cast<std::size_t>(y * kSamples + j) * sw + x * kSamples + i) * 3];
                        sum += shade(camera_.centre, Eigen::Vector3d(d[0], d[1], d[2]));
                    }
                out(x, y) = static_cast<std::uint8_t>(std::lround(std::clamp(sum / (kSamples * kSamples), 0.0, 255.0)));
            }
        return out;
    }

private:
    TrueCamera camera_;
    int width_, height_;
    std::vector<float> dirs_;
};

// A printed chessboard: columns x rows inner corners, corner (i, j) at (j·square, i·square, 0) of
// the board's frame, a white margin, posed in the world by `turn` and `origin`.
struct BoardPose {
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

inline Eigen::Vector3d board_point(const BoardPose& p, double a, double b) { return p.origin + p.turn * Eigen::Vector3d(a, b, 0); }

inline double board_gray(const BoardPose& pose, int columns, int rows, double square, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d) {
    const Eigen::Vector3d ob = pose.turn.transpose() * (o - pose.origin), db = pose.turn.transpose() * d;
    const double s = -ob.z() / db.z();
    if (!(s > 0)) return 110;
    const double a = (ob.x() + s * db.x()) / square, b = (ob.y() + s * db.y()) / square;
    if (a < -1.8 || a > columns + 0.8 || b < -1.8 || b > rows + 0.8) return 110;  // the wall behind
    if (a < -1 || a > columns || b < -1 || b > rows) return 235;                  // the white margin
    return (static_cast<int>(std::floor(a)) + static_cast<int>(std::floor(b))) & 1 ? 235 : 20;
}

// Smooth random texture: bilinear value noise over a lattice of `cell` mm, two octaves.
inline double lattice(std::int64_t i, std::int64_t j, std::uint32_t seed) {
    std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ seed;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<double>(h & 0xFFFF) / 65535.0;
}
inline double value_noise(double x, double y, std::uint32_t seed) {
    const double fx = std::floor(x), fy = std::floor(y), tx = x - fx, ty = y - fy;
    const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
    const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed), c = lattice(i, j + 1, seed), e = lattice(i + 1, j + 1, seed);
    return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + e * tx) * ty;
}

// A textured plane at world depth z_mm, a rectangle (or, with infinite bounds, the background).
struct ScenePlane {
    double z_mm, x0, x1, y0, y1;
    std::uint32_t seed;
};

// The nearest plane a ray meets: its index, or −1.
inline int hit_plane(const std::vector<ScenePlane>& planes, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& x,
                     double& y) {
    int best = -1;
    double best_z = INFINITY;
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const ScenePlane& p = planes[k];
        const double s = (p.z_mm - o.z()) / d.z();
        if (!(s > 0) || p.z_mm >= best_z) continue;
        const double hx = o.x() + s * d.x(), hy = o.y() + s * d.y();
        if (hx < p.x0 || hx > p.x1 || hy < p.y0 || hy > p.y1) continue;
        best = static_cast<int>(k), best_z = p.z_mm, x = hx, y = hy;
    }
    return best;
}

inline double scene_gray(const std::vector<ScenePlane>& planes, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    double x = 0, y = 0;
    const int k = hit_plane(planes, o, d, x, y);
    if (k < 0) return 0;
    const std::uint32_t s = planes[k].seed;
    return 30 + 150 * value_noise(x / 6.0, y / 6.0, s) + 50 * value_noise(x / 2.5, y / 2.5, s + 1);
}

}  // namespace videt::test
