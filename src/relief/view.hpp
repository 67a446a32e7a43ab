#pragma once
// The rotated viewpoint of the paper's Fig. 6, shared by the VRML Viewpoint and the renderer:
// a camera looking at the centre of the model's bounding box, turned by yaw about the model's
// vertical (y) axis and raised by pitch, far enough for the bounding sphere to fit its field
// of view. Camera axes are those of VRML/OpenGL: it looks along its −z, up is its +y.
#include <Eigen/Geometry>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct ViewCamera {
    Eigen::Matrix3d rotation;  // camera axes (columns: right, up, back) in the model frame
    Vec3 eye_mm;
    Vec3 target_mm;
    double fov_rad;
};

inline ViewCamera rotated_view(const Bounds& bounds, double yaw_deg, double pitch_deg, double fov_deg) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    ViewCamera camera;
    camera.rotation = (Eigen::AngleAxisd(yaw_deg * kDeg, Vec3::UnitY()) *
                       Eigen::AngleAxisd(-pitch_deg * kDeg, Vec3::UnitX())).toRotationMatrix();
    camera.target_mm = 0.5 * (bounds.min_mm + bounds.max_mm);
    camera.fov_rad = fov_deg * kDeg;
    const double radius = std::max(0.5 * (bounds.max_mm - bounds.min_mm).norm(), 1e-3);
    camera.eye_mm = camera.target_mm + camera.rotation.col(2) * (radius / std::sin(0.5 * camera.fov_rad));
    return camera;
}

}  // namespace videt::relief
