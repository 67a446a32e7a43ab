// God-object contact on analytic surfaces (plane, tilted plane, step, thin ridge, wedge) and on
// relief models: the proxy never ends below the surface, slides along it, never passes through
// a 1 mm ridge crossed at 200 mm/s, and gives k·(proxy − thimble).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "videt/haptics/contact/proxy_contact.hpp"
#include "videt/haptics/device/random.hpp"
#include "videt/haptics/contact/relief_surface.hpp"
#include "videt/haptics/contact/surface.hpp"

namespace videt::haptics {
namespace {

TEST(ProxyContact, FreeSpaceFollowsTheThimble) {
    PlaneSurface plane(0.0);
    ProxyContact proxy;
    proxy.reset(&plane, Vec3(10, 10, 5));
    ProxyState s;
    proxy.update(&plane, Vec3(12, 11, 3), Vec3::Zero(), s);
    EXPECT_FALSE(s.contact);
    EXPECT_EQ(s.force_n, Vec3::Zero());
    EXPECT_LT((s.proxy_mm - Vec3(12, 11, 3)).norm(), 1e-12);
}

TEST(ProxyContact, PressingAPlaneGivesSpringForceAlongTheNormal) {
    PlaneSurface plane(10.0);
    ProxyParams p;
    ProxyContact proxy(p);
    proxy.reset(&plane, Vec3(50, 50, 12));
    ProxyState s;
    proxy.update(&plane, Vec3(50, 50, 8), Vec3::Zero(), s);
    ASSERT_TRUE(s.contact);
    EXPECT_NEAR(s.proxy_mm.z(), 10.0, 1e-9);
    EXPECT_NEAR(s.force_n.z(), p.stiffness_n_per_mm * 2.0, 1e-9);
    EXPECT_NEAR(s.force_n.head<2>().norm(), 0.0, 1e-9);
    // Damping: moving into the surface stiffens the push, moving out softens it, never pulls.
    proxy.update(&plane, Vec3(50, 50, 8), Vec3(0, 0, -100), s);
    EXPECT_NEAR(s.force_n.z(), p.stiffness_n_per_mm * 2.0 + p.damping_n_s_per_mm * 100, 1e-9);
    proxy.update(&plane, Vec3(50, 50, 9.99), Vec3(0, 0, 1e5), s);
    EXPECT_GE(s.force_n.z(), 0.0);
}

TEST(ProxyContact, SlidesAlongATiltedPlaneToTheNearestPoint) {
    PlaneSurface plane(5.0, 0.5, -0.2);
    ProxyContact proxy;
    proxy.reset(&plane, Vec3(20, 20, 30));
    ProxyState s;
    NoiseSource rng(3);
    Vec3 goal(20, 20, 30);
    for (int k = 0; k < 2000; ++k) {
        goal += Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.25));
        proxy.update(&plane, goal, Vec3::Zero(), s);
        const double h = plane.height_mm(s.proxy_mm.x(), s.proxy_mm.y());
        ASSERT_GE(s.proxy_mm.z(), h - 1e-6);
        if (goal.z() < plane.height_mm(goal.x(), goal.y())) {
            // Below the plane: the proxy is the goal's orthogonal projection onto it.
            const Vec3 n = plane.normal(0, 0);
            const Vec3 projected = goal - n * n.dot(goal - Vec3(0, 0, 5.0));
            ASSERT_LT((s.proxy_mm - projected).norm(), 1e-6) << "step " << k;
            ASSERT_TRUE(s.contact);
        }
    }
}

// Crossing an obstacle: the thimble moves straight through it at speed, pressed below its top.
void cross_and_check(const Surface& surface, double wall_x_mm, double wall_width_mm, double z_mm, double speed_mm_s,
                     double dt_s) {
    ProxyContact proxy;
    Vec3 goal(wall_x_mm - 10.0, 5.0, z_mm + 5.0);
    proxy.reset(&surface, goal);
    ProxyState s;
    goal.z() = z_mm;
    double max_proxy_x = -1e9;
    const int steps = static_cast<int>((20.0 + wall_width_mm) / (speed_mm_s * dt_s)) + 1;
    for (int k = 0; k < steps; ++k) {
        goal.x() += speed_mm_s * dt_s;
        proxy.update(&surface, goal, Vec3(speed_mm_s, 0, 0), s);
        max_proxy_x = std::max(max_proxy_x, s.proxy_mm.x());
        const double h = surface.height_mm(s.proxy_mm.x(), s.proxy_mm.y());
        ASSERT_GE(s.proxy_mm.z(), h - 1e-6) << "proxy below the surface at step " << k;
    }
    // The thimble ended 10 mm past the obstacle; the proxy is still on the near side of it.
    EXPECT_GT(goal.x(), wall_x_mm + wall_width_mm + 9.0);
    EXPECT_LE(max_proxy_x, wall_x_mm + 1e-6);
    EXPECT_TRUE(s.contact);
    EXPECT_LT(s.force_n.x(), 0.0);  // pulls the finger back
}

TEST(ProxyContact, ThinRidgeCrossedAt200mmPerSecondDoesNotPopThrough) {
    // 1 mm thick, 10 mm high ridge with vertical walls; the finger 3 mm above the ground.
    const ProfileSurface ridge = ProfileSurface::ridge(50.0, 1.0, 10.0);
    cross_and_check(ridge, 49.5, 1.0, 3.0, 200.0, 1e-3);
    // Even a much faster crossing (2 m/s: 2 mm per tick, twice the ridge's thickness).
    cross_and_check(ridge, 49.5, 1.0, 3.0, 2000.0, 1e-3);
}

TEST(ProxyContact, StepAndWedge) {
    const ProfileSurface step = ProfileSurface::step(30.0, 0.0, 15.0);
    cross_and_check(step, 30.0, 0.0, 5.0, 200.0, 1e-3);
    // A wedge: pressed and moved across, the proxy climbs one flank and comes down the other.
    const ProfileSurface wedge = ProfileSurface::wedge(50.0, 5.0, 4.0);
    ProxyContact proxy;
    ProxyState s;
    proxy.reset(&wedge, Vec3(40, 0, 1));
    double top = 0.0;
    for (int k = 0; k < 200; ++k) {
        proxy.update(&wedge, Vec3(40 + 0.1 * k, 0, 1.0), Vec3::Zero(), s);
        ASSERT_GE(s.proxy_mm.z(), wedge.height_mm(s.proxy_mm.x(), 0) - 1e-6);
        top = std::max(top, s.proxy_mm.z());
    }
    EXPECT_NEAR(s.proxy_mm.x(), 59.9, 1e-6);  // back on the ground beyond the wedge
    EXPECT_GT(top, 2.0);
}

TEST(ProxyContact, HeldAtAWallItFollowsTheThimbleUpAndOver) {
    // Pressed against a 7 mm step, then lifted above it: the proxy slides up the wall's face
    // and onto the top, never stuck at the foot pulling the finger down.
    const ProfileSurface step = ProfileSurface::step(80.0, 5.0, 12.0);
    ProxyContact proxy;
    ProxyState s;
    proxy.reset(&step, Vec3(75, 0, 8));
    proxy.update(&step, Vec3(78, 0, 4.5), Vec3::Zero(), s);
    proxy.update(&step, Vec3(82, 0, 4.5), Vec3::Zero(), s);  // into the wall, below the foot level
    EXPECT_NEAR(s.proxy_mm.x(), 80.0, 1e-9);
    EXPECT_NEAR(s.proxy_mm.z(), 5.0, 1e-9);
    proxy.update(&step, Vec3(82, 0, 9.0), Vec3::Zero(), s);  // still below the top: up the wall's face
    EXPECT_NEAR(s.proxy_mm.x(), 80.0, 1e-9);
    EXPECT_NEAR(s.proxy_mm.z(), 9.0, 1e-9);
    EXPECT_LT(s.force_n.x(), 0.0);
    EXPECT_NEAR(s.force_n.z(), 0.0, 1e-9);
    proxy.update(&step, Vec3(82, 0, 14.0), Vec3::Zero(), s);  // above the top: free
    EXPECT_FALSE(s.contact);
    EXPECT_LT((s.proxy_mm - Vec3(82, 0, 14)).norm(), 1e-9);
}

TEST(ProxyContact, FrictionSticksInsideTheConeAndSlidesOutside) {
    PlaneSurface plane(0.0);
    ProxyParams p;
    p.static_friction = 0.5;
    p.dynamic_friction = 0.3;
    ProxyContact proxy(p);
    ProxyState s;
    proxy.reset(&plane, Vec3(0, 0, 1));
    proxy.update(&plane, Vec3(0, 0, -2), Vec3::Zero(), s);  // pressed 2 mm
    proxy.update(&plane, Vec3(0.5, 0, -2), Vec3::Zero(), s);  // tangential 0.5 < 0.5·2: stick
    EXPECT_NEAR(s.proxy_mm.x(), 0.0, 1e-9);
    proxy.update(&plane, Vec3(3, 0, -2), Vec3::Zero(), s);  // 3 > 1: slide, lagging 0.3·2 mm
    EXPECT_NEAR(s.proxy_mm.x(), 3.0 - 0.6, 1e-9);
    EXPECT_LT(s.force_n.x(), 0.0);
}

TEST(ProxyContact, NonFiniteThimbleAndEmptySurface) {
    PlaneSurface plane(0.0);
    ProxyContact proxy;
    ProxyState s;
    proxy.reset(&plane, Vec3(0, 0, 1));
    proxy.update(&plane, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), Vec3::Zero(), s);
    EXPECT_FALSE(s.contact);
    EXPECT_EQ(s.force_n, Vec3::Zero());
    EXPECT_TRUE(s.proxy_mm.allFinite());
    const ReliefSurface empty(std::make_shared<const relief::ReliefModel>());
    proxy.update(&empty, Vec3(0, 0, -5), Vec3::Zero(), s);
    EXPECT_FALSE(s.contact);
    EXPECT_EQ(s.force_n, Vec3::Zero());
    proxy.update(nullptr, Vec3(0, 0, -5), Vec3::Zero(), s);
    EXPECT_FALSE(s.contact);
}

TEST(ProxyContact, ModelRisingUnderTheProxyLiftsIt) {
    PlaneSurface low(0.0), high(8.0);
    ProxyContact proxy;
    ProxyState s;
    proxy.reset(&low, Vec3(0, 0, 1));
    proxy.update(&low, Vec3(0, 0, -1), Vec3::Zero(), s);
    proxy.update(&high, Vec3(0, 0, -1), Vec3::Zero(), s);
    EXPECT_NEAR(s.proxy_mm.z(), 8.0, 1e-9);
    EXPECT_TRUE(s.contact);
}

// A relief model with a 1 mm ridge: disparity 10 px background, 40 px on a 4-px-wide band
// (0.25 mm per px → 1 mm), 30 mm high.
std::shared_ptr<const relief::ReliefModel> ridge_model() {
    ImageF32 disparity(400, 200, 1, 10.0f);
    for (int y = 0; y < 200; ++y)
        for (int x = 198; x < 202; ++x) disparity(x, y) = 40.0f;
    relief::ReliefParams params;
    params.width_mm = 399 * 0.25;
    return std::make_shared<const relief::ReliefModel>(relief::ReliefModel::build(disparity, params));
}

TEST(ProxyContact, ReliefRidgeCrossedAt200mmPerSecondDoesNotPopThrough) {
    const auto model = ridge_model();
    const ReliefSurface surface(model);
    ASSERT_NEAR(model->spacing_mm(), 0.25, 1e-12);
    // Ridge vertices at x = 198..201 · 0.25 mm: its flanks rise over (197, 198) and fall over (201, 202) · 0.25.
    const double near_foot = 197 * 0.25, far_foot = 202 * 0.25;
    ProxyContact proxy;
    ProxyState s;
    for (double y : {10.0, 20.13, 33.3}) {
        for (double z : {1.0, 10.0, 25.0}) {
            Vec3 goal(near_foot - 8.0, y, 35.0);
            proxy.reset(&surface, goal);
            goal.z() = z;
            double max_x = -1e9;
            for (int k = 0; k < 100; ++k) {
                goal.x() += 0.2;  // 200 mm/s at 1 kHz
                proxy.update(&surface, goal, Vec3(200, 0, 0), s);
                max_x = std::max(max_x, s.proxy_mm.x());
                ASSERT_GE(s.proxy_mm.z(), surface.height_mm(s.proxy_mm.x(), s.proxy_mm.y()) - 1e-6);
            }
            EXPECT_GT(goal.x(), far_foot + 5.0);
            EXPECT_LT(max_x, 200 * 0.25) << "y " << y << " z " << z;  // never past the ridge's top
            EXPECT_TRUE(s.contact);
        }
    }
}

}  // namespace
}  // namespace videt::haptics
