// Wire lengths and directions, and the position of the thimble from measured lengths.
#include "videt/haptics/device/wire_geometry.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace videt::haptics {

void wire_lengths_and_directions(const WireDeviceConfig& device, const Vec3& thimble_mm, PerWire& length_mm,
                                 WireDirections& directions) {
    for (int k = 0; k < device.wire_count; ++k) {
        const Vec3 d = device.anchors_mm[k] - thimble_mm;
        const double len = d.norm();
        length_mm[k] = len;
        directions.col(k) = len > 1e-12 ? Vec3(d / len) : Vec3::UnitZ();
    }
}

PositionSolver::PositionSolver(const WireDeviceConfig& device) : wire_count_(device.wire_count), anchors_(device.anchors_mm) {
    const Vec3 centre = 0.5 * (device.workspace_min_mm + device.workspace_max_mm);
    if (wire_count_ == 3) {
        const Vec3& a1 = anchors_[0];
        const Vec3 e12 = anchors_[1] - a1, e13 = anchors_[2] - a1;
        d_ = e12.norm();
        ex_ = e12 / d_;
        i_ = ex_.dot(e13);
        ey_ = (e13 - i_ * ex_).normalized();
        j_ = ey_.dot(e13);
        ez_ = ex_.cross(ey_);
        // The workspace lies wholly on one side of the anchor plane (validate): choose that side.
        if (ez_.dot(centre - a1) < 0.0) ez_ = -ez_;
    } else if (wire_count_ >= 4) {
        const int m = wire_count_ - 1;
        Eigen::Matrix<double, Eigen::Dynamic, 3> a(m, 3);
        for (int k = 0; k < m; ++k) a.row(k) = 2.0 * (anchors_[k + 1] - anchors_[0]).transpose();
        const Eigen::Matrix3d ata = a.transpose() * a;
        const Eigen::Matrix<double, 3, Eigen::Dynamic> p = ata.ldlt().solve(a.transpose());
        pinv_.leftCols(m) = p;
    }
}

bool PositionSolver::solve(const PerWire& length_mm, const Vec3& wire1_direction, Vec3& thimble_mm) const {
    for (int k = 0; k < wire_count_; ++k)
        if (!std::isfinite(length_mm[k]) || length_mm[k] < 0.0) return false;
    if (wire_count_ == 1) {
        const double n = wire1_direction.norm();
        if (!std::isfinite(n) || n < 1e-9) return false;
        thimble_mm = anchors_[0] + length_mm[0] * (wire1_direction / n);
        return true;
    }
    if (wire_count_ == 3) {
        const double r1 = length_mm[0], r2 = length_mm[1], r3 = length_mm[2];
        const double x = (r1 * r1 - r2 * r2 + d_ * d_) / (2.0 * d_);
        const double y = (r1 * r1 - r3 * r3 + i_ * i_ + j_ * j_) / (2.0 * j_) - (i_ / j_) * x;
        const double z2 = r1 * r1 - x * x - y * y;
        // Spheres that miss each other (inconsistent lengths) would put the thimble on the
        // anchor plane, outside the workspace: no position.
        if (!(z2 > 0.0)) return false;
        thimble_mm = anchors_[0] + x * ex_ + y * ey_ + std::sqrt(z2) * ez_;
        return true;
    }
    // Four or more: linear least squares on differences of squared lengths, then two
    // Gauss–Newton steps on the lengths themselves (the optimal fit when lengths are noisy).
    const int m = wire_count_ - 1;
    const double a1sq = anchors_[0].squaredNorm(), l1sq = length_mm[0] * length_mm[0];
    Eigen::Matrix<double, kMaxWires - 1, 1> b = Eigen::Matrix<double, kMaxWires - 1, 1>::Zero();
    for (int k = 0; k < m; ++k)
        b[k] = anchors_[k + 1].squaredNorm() - a1sq + l1sq - length_mm[k + 1] * length_mm[k + 1];
    Vec3 x = pinv_ * b;
    for (int iter = 0; iter < 2; ++iter) {
        Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
        Vec3 jtr = Vec3::Zero();
        for (int k = 0; k < wire_count_; ++k) {
            const Vec3 d = x - anchors_[k];
            const double len = d.norm();
            if (len < 1e-9) continue;
            const Vec3 g = d / len;
            jtj += g * g.transpose();
            jtr += g * (len - length_mm[k]);
        }
        const Vec3 step = jtj.ldlt().solve(jtr);
        if (!step.allFinite()) break;
        x -= step;
    }
    if (!x.allFinite()) return false;
    thimble_mm = x;
    return true;
}

}  // namespace videt::haptics
