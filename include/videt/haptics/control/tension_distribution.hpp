#pragma once
// Tension distribution: the wire tensions (N), each within [t_min, t_max], whose resultant
// force on the thimble is nearest to the wanted force (N) — a bounded least-squares problem
//     minimise ‖U t − f‖² + λ‖t‖²  subject to  t_min ≤ t ≤ t_max,
// with U the unit wire directions (thimble → anchor). The tiny λ (1e-6 by default) only picks
// the smallest tensions when several give the same force (four or more wires); for one wire
// the answer is clamp(u·f), for three wires U⁻¹f when that lies within the bounds.
// Solved exactly by a primal active-set method on the K×K normal equations; never allocates.
#include "videt/haptics/common.hpp"
#include "videt/haptics/device/wire_geometry.hpp"

namespace videt::haptics {

struct TensionSolution {
    PerWire tension_n{};         // within [t_min, t_max], always
    Vec3 force_n = Vec3::Zero(); // the resultant U t: the feasible force nearest to the request
    double residual_n = 0.0;     // ‖U t − f‖
    bool clipped = false;        // residual above clip_tolerance_n: the request was not feasible
};

class TensionDistributor {
public:
    TensionDistributor(int wire_count, double tension_min_n, double tension_max_n, double regularisation = 1e-6,
                       double clip_tolerance_n = 0.01);

    // A non-finite force or direction gives every wire t_min (and clipped = true).
    void solve(const WireDirections& directions, const Vec3& force_n, TensionSolution& out) const;

    int wire_count() const { return wire_count_; }
    double tension_min_n() const { return t_min_; }
    double tension_max_n() const { return t_max_; }
    double regularisation() const { return lambda_; }

private:
    int wire_count_;
    double t_min_, t_max_, lambda_, clip_tol_;
};

}  // namespace videt::haptics
