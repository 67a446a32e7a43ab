// Tension distribution against a brute-force solution: every active set (each wire free, at
// its lower or at its upper bound: 3^K cases) solved exactly, the best feasible one kept.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "videt/haptics/device/random.hpp"
#include "videt/haptics/control/tension_distribution.hpp"
#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/device/wire_geometry.hpp"

namespace videt::haptics {
namespace {

using Vec8 = Eigen::Matrix<double, kMaxWires, 1>;
using Mat8 = Eigen::Matrix<double, kMaxWires, kMaxWires>;

double objective(const WireDirections& u, int n, const Vec8& t, const Vec3& f, double lambda) {
    Vec3 r = -f;
    for (int k = 0; k < n; ++k) r += t[k] * u.col(k);
    return r.squaredNorm() + lambda * t.head(n).squaredNorm();
}

// The reference: minimise ‖U t − f‖² + λ‖t‖² on the box by trying all 3^n active sets
// (fixed-size matrices padded with the identity beyond the wires in use).
Vec8 brute_force(const WireDirections& u, int n, const Vec3& f, double lo, double hi, double lambda) {
    Mat8 h = Mat8::Identity();
    Vec8 g = Vec8::Zero();
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) h(r, c) = u.col(r).dot(u.col(c)) + (r == c ? lambda : 0.0);
        g[r] = u.col(r).dot(f);
    }
    int cases = 1;
    for (int k = 0; k < n; ++k) cases *= 3;
    double best = std::numeric_limits<double>::infinity();
    Vec8 best_t = Vec8::Constant(lo);
    for (int c = 0; c < cases; ++c) {
        Vec8 t = Vec8::Zero();
        bool is_free[kMaxWires] = {};
        int code = c;
        for (int k = 0; k < n; ++k) {
            const int s = code % 3;
            code /= 3;
            is_free[k] = s == 0;
            t[k] = s == 1 ? lo : hi;
        }
        // Free wires: H_FF t_F = g_F − H_FB t_B (other rows: identity, zero).
        Mat8 a = Mat8::Identity();
        Vec8 rhs = Vec8::Zero();
        for (int r = 0; r < n; ++r) {
            if (!is_free[r]) continue;
            rhs[r] = g[r];
            for (int k = 0; k < n; ++k) {
                if (is_free[k]) a(r, k) = h(r, k);
                else rhs[r] -= h(r, k) * t[k];
            }
        }
        const Vec8 sol = a.ldlt().solve(rhs);
        for (int r = 0; r < n; ++r)
            if (is_free[r]) t[r] = sol[r];
        bool feasible = true;
        for (int k = 0; k < n; ++k) feasible = feasible && t[k] >= lo - 1e-12 && t[k] <= hi + 1e-12;
        if (!feasible) continue;
        const double v = objective(u, n, t, f, lambda);
        if (v < best) {
            best = v;
            best_t = t;
        }
    }
    return best_t;
}

Vec3 random_unit(NoiseSource& rng) {
    Vec3 v(rng.gaussian(), rng.gaussian(), rng.gaussian());
    return v.normalized();
}

void check_random(int wires, const WireDeviceConfig* layout, int trials, std::uint64_t seed) {
    NoiseSource rng(seed);
    const double lo = 0.5, hi = 20.0, lambda = 1e-6;
    TensionDistributor dist(wires, lo, hi, lambda);
    int clipped = 0;
    for (int trial = 0; trial < trials; ++trial) {
        WireDirections u = WireDirections::Zero();
        if (layout) {
            // Directions of the real device from a random point of its workspace.
            const Vec3 p(rng.uniform(layout->workspace_min_mm.x(), layout->workspace_max_mm.x()),
                         rng.uniform(layout->workspace_min_mm.y(), layout->workspace_max_mm.y()),
                         rng.uniform(layout->workspace_min_mm.z(), layout->workspace_max_mm.z()));
            PerWire len{};
            wire_lengths_and_directions(*layout, p, len, u);
        } else {
            for (int k = 0; k < wires; ++k) u.col(k) = random_unit(rng);
        }
        // Forces from small to beyond the device's reach, in every direction.
        const Vec3 f = random_unit(rng) * rng.uniform(0.0, 30.0);
        TensionSolution sol;
        dist.solve(u, f, sol);
        const Vec8 ref = brute_force(u, wires, f, lo, hi, lambda);
        Vec8 got = Vec8::Zero();
        for (int k = 0; k < wires; ++k) {
            got[k] = sol.tension_n[k];
            ASSERT_GE(sol.tension_n[k], lo);
            ASSERT_LE(sol.tension_n[k], hi);
        }
        const double ov = objective(u, wires, got, f, lambda), orf = objective(u, wires, ref, f, lambda);
        EXPECT_LE(ov, orf + 1e-9 * (1.0 + orf)) << "trial " << trial;
        EXPECT_LT((got - ref).head(wires).norm(), 1e-6 * (1.0 + ref.head(wires).norm())) << "trial " << trial;
        Vec3 applied = Vec3::Zero();
        for (int k = 0; k < wires; ++k) applied += got[k] * u.col(k);
        EXPECT_LT((applied - sol.force_n).norm(), 1e-9);
        EXPECT_NEAR(sol.residual_n, (applied - f).norm(), 1e-9);
        clipped += sol.clipped ? 1 : 0;
    }
    // The random forces include infeasible requests (and, with three or more wires, feasible ones).
    EXPECT_GT(clipped, 0);
    if (wires >= 3) {
        EXPECT_LT(clipped, trials);
    }
}

TEST(TensionDistribution, MatchesBruteForceOneWire) { check_random(1, nullptr, 500, 11); }
TEST(TensionDistribution, MatchesBruteForceThreeWires) { check_random(3, nullptr, 2000, 12); }
TEST(TensionDistribution, MatchesBruteForceFourWires) { check_random(4, nullptr, 2000, 13); }
TEST(TensionDistribution, MatchesBruteForceSixWires) { check_random(6, nullptr, 300, 14); }

TEST(TensionDistribution, MatchesBruteForceOnTheDefaultDevices) {
    const WireDeviceConfig three = default_device_config("three-wire");
    const WireDeviceConfig four = default_device_config("four-wire");
    check_random(3, &three, 2000, 21);
    check_random(4, &four, 2000, 22);
}

TEST(TensionDistribution, ThreeWiresInvertExactlyInsideTheBounds) {
    const WireDeviceConfig d = default_device_config("three-wire");
    PerWire len{};
    WireDirections u;
    wire_lengths_and_directions(d, Vec3(80, 60, 15), len, u);
    const Eigen::Vector3d t_true(2.0, 3.0, 4.0);
    const Vec3 f = u.leftCols(3) * t_true;
    TensionDistributor dist(3, d.tension_min_n, d.tension_max_n);
    TensionSolution sol;
    dist.solve(u, f, sol);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sol.tension_n[k], t_true[k], 1e-4);
    EXPECT_FALSE(sol.clipped);
}

TEST(TensionDistribution, NonFiniteInputGivesMinimumTension) {
    TensionDistributor dist(3, 0.5, 20.0);
    WireDirections u = WireDirections::Zero();
    u.col(0) = Vec3::UnitX();
    u.col(1) = Vec3::UnitY();
    u.col(2) = Vec3::UnitZ();
    TensionSolution sol;
    dist.solve(u, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), sol);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sol.tension_n[k], 0.5);
    u.col(1) = Vec3(std::numeric_limits<double>::infinity(), 0, 0);
    dist.solve(u, Vec3(1, 1, 1), sol);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sol.tension_n[k], 0.5);
}

}  // namespace
}  // namespace videt::haptics
