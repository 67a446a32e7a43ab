#pragma once
// Wire geometry of a device: lengths (mm) and unit directions from the thimble to each anchor,
// and the inverse problem, the thimble position (mm) from the measured wire lengths —
// trilateration for three wires (closed form, the mirror solution on the workspace side),
// least squares for four or more, and length × measured direction for one wire.
#include <Eigen/Core>

#include "videt/haptics/common.hpp"
#include "videt/haptics/device/wire_device_config.hpp"

namespace videt::haptics {

// Columns: unit vectors from the thimble toward each anchor (only the first wire_count used).
using WireDirections = Eigen::Matrix<double, 3, kMaxWires>;

// Length of every wire (mm) and its unit direction from `thimble_mm` toward its anchor.
// A thimble on an anchor (zero length) gets direction +z for that wire.
void wire_lengths_and_directions(const WireDeviceConfig& device, const Vec3& thimble_mm, PerWire& length_mm,
                                 WireDirections& directions);

class PositionSolver {
public:
    // Precomputes the anchor frame (three wires) or the least-squares matrix (four or more).
    // The device must have passed validate().
    explicit PositionSolver(const WireDeviceConfig& device);

    // Thimble position from the wire lengths (mm). The one-wire device also needs the unit
    // direction of its wire from the anchor toward the thimble (direction sensor). Returns
    // false (and leaves `thimble_mm` untouched) when an input is not finite or the lengths do
    // not meet in a point (then no position is trusted). Never allocates.
    bool solve(const PerWire& length_mm, const Vec3& wire1_direction, Vec3& thimble_mm) const;

private:
    int wire_count_ = 0;
    std::array<Vec3, kMaxWires> anchors_{};
    // Three wires: orthonormal frame at anchor 1, ex toward anchor 2, ez toward the workspace.
    Vec3 ex_ = Vec3::UnitX(), ey_ = Vec3::UnitY(), ez_ = Vec3::UnitZ();
    double d_ = 0.0, i_ = 0.0, j_ = 0.0;
    // Four or more: x = P · b with b_k = |A_k|² − |A_1|² + l_1² − l_k²  (k = 2..n), P = pinv(2·(A_k − A_1)).
    Eigen::Matrix<double, 3, kMaxWires - 1> pinv_ = Eigen::Matrix<double, 3, kMaxWires - 1>::Zero();
};

}  // namespace videt::haptics
