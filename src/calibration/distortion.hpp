#pragma once
// The lens model of calibration.hpp, shared by the rectification maps and the calibration's
// checks: normalised (x, y) → distorted (x', y') by OpenCV's rational model with tangential terms.
#include <array>

namespace videt::calibration::lens {

// `radial` is the rational factor (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶).
inline void distort(const std::array<double, 8>& k, double x, double y, double& xd, double& yd, double& radial) {
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    radial = (1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6);
    xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
    yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
}

}  // namespace videt::calibration::lens
