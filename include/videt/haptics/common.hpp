#pragma once
// Shared vocabulary of the haptic code: 3-vectors in millimetres (or N, mm/s), the most wires a
// device may have, and fixed-capacity per-wire arrays (real-time code never allocates).
// Units everywhere: mm, N, s; torques N·m; angles rad; masses kg.
#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace videt::haptics {

using Vec3 = Eigen::Vector3d;

// Largest wire count a device may declare (SPIDAR-like devices use 4, some 8).
inline constexpr int kMaxWires = 8;

// One value per wire; only the first wire_count entries are meaningful.
using PerWire = std::array<double, kMaxWires>;

}  // namespace videt::haptics
