// The relief model as a haptic surface: height and normal agree with the model's own queries,
// and the exact grid walk finds the same first entry as a brute-force test of every triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "videt/haptics/device/random.hpp"
#include "videt/haptics/contact/relief_surface.hpp"

namespace videt::haptics {
namespace {

// A rough relief: smooth hills plus random depth jumps (blocks nearer than their surroundings).
std::shared_ptr<const relief::ReliefModel> rough_model(std::uint64_t seed) {
    NoiseSource rng(seed);
    ImageF32 d(48, 36, 1);
    for (int y = 0; y < d.height(); ++y)
        for (int x = 0; x < d.width(); ++x) d(x, y) = 20.0f + 5.0f * std::sin(x * 0.3f) * std::cos(y * 0.25f);
    for (int b = 0; b < 8; ++b) {
        const int x0 = static_cast<int>(rng.uniform(0, 40)), y0 = static_cast<int>(rng.uniform(0, 30));
        const int w = 1 + static_cast<int>(rng.uniform(0, 6)), h = 1 + static_cast<int>(rng.uniform(0, 6));
        const float jump = static_cast<float>(rng.uniform(5, 25));
        for (int y = y0; y < std::min(y0 + h, d.height()); ++y)
            for (int x = x0; x < std::min(x0 + w, d.width()); ++x) d(x, y) += jump;
    }
    relief::ReliefParams p;
    p.width_mm = 47.0;  // 1 mm spacing
    return std::make_shared<const relief::ReliefModel>(relief::ReliefModel::build(d, p));
}

// Segment–triangle crossing parameter (Möller–Trumbore), or −1.
double crossing(const Vec3& from, const Vec3& dir, const relief::Triangle& t) {
    const Vec3 e1 = t.vertex_mm[1] - t.vertex_mm[0], e2 = t.vertex_mm[2] - t.vertex_mm[0];
    const Vec3 q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-14) return -1.0;
    const Vec3 s = from - t.vertex_mm[0];
    const double u = s.dot(q) / det;
    if (u < 0.0 || u > 1.0) return -1.0;
    const Vec3 r = s.cross(e1);
    const double v = dir.dot(r) / det;
    if (v < 0.0 || u + v > 1.0) return -1.0;
    const double f = e2.dot(r) / det;
    return f >= 0.0 && f <= 1.0 ? f : -1.0;
}

TEST(ReliefSurface, HeightAndNormalMatchTheModel) {
    const auto model = rough_model(1);
    const ReliefSurface surface(model);
    NoiseSource rng(2);
    for (int k = 0; k < 5000; ++k) {
        const double x = rng.uniform(0, model->extent_x_mm()), y = rng.uniform(0, model->extent_y_mm());
        const auto sample = model->sample_at(x, y);
        ASSERT_TRUE(sample);
        EXPECT_NEAR(surface.height_mm(x, y), sample->height_mm, 1e-9);
        EXPECT_LT((surface.normal(x, y) - sample->normal).norm(), 1e-9);
    }
    // Past the border the border's heights continue.
    EXPECT_NEAR(surface.height_mm(-5.0, 10.0), *model->height_at(0.0, 10.0), 1e-9);
    EXPECT_NEAR(surface.height_mm(60.0, 10.0), *model->height_at(model->extent_x_mm(), 10.0), 1e-9);
}

TEST(ReliefSurface, FirstEntryMatchesBruteForce) {
    for (std::uint64_t seed : {3u, 4u}) {
        const auto model = rough_model(seed);
        const ReliefSurface surface(model);
        NoiseSource rng(seed * 7);
        int hits = 0;
        for (int trial = 0; trial < 1500; ++trial) {
            const double ex = model->extent_x_mm(), ey = model->extent_y_mm();
            Vec3 from(rng.uniform(0, ex), rng.uniform(0, ey), 0.0);
            from.z() = surface.height_mm(from.x(), from.y()) + rng.uniform(0.01, 20.0);
            // Short (haptic-tick-like) and long segments, in every direction, often downward.
            const double len = trial % 2 ? rng.uniform(0.1, 3.0) : rng.uniform(3.0, 40.0);
            Vec3 dir(rng.gaussian(), rng.gaussian(), rng.gaussian() - 0.8);
            Vec3 to = from + len * dir.normalized();
            to.x() = std::clamp(to.x(), 0.0, ex);
            to.y() = std::clamp(to.y(), 0.0, ey);
            double best = 2.0;
            Vec3 best_normal = Vec3::Zero();
            for (int t = 0; t < model->triangle_slots(); ++t) {
                if (!model->triangle_valid(t)) continue;
                const relief::Triangle tri = model->triangle(t);
                const double f = crossing(from, to - from, tri);
                if (f >= 0.0 && f < best) {
                    best = f;
                    best_normal = tri.normal;
                }
            }
            SurfaceEntry e;
            const bool hit = surface.first_entry(from, to, 1e-9, e);
            // A segment that only touches the surface at its very end may count either way.
            if (best < 1.0 - 1e-9) {
                ASSERT_TRUE(hit) << "trial " << trial;
                EXPECT_NEAR(e.fraction, best, 1e-7) << "trial " << trial;
                EXPECT_LT((e.normal - best_normal).norm(), 1e-6) << "trial " << trial;
                EXPECT_NEAR(e.point_mm.z(), surface.height_mm(e.point_mm.x(), e.point_mm.y()), 1e-6);
                ++hits;
            } else if (best > 1.0) {
                EXPECT_FALSE(hit) << "trial " << trial;
            }
        }
        EXPECT_GT(hits, 300);
    }
}

TEST(ReliefSurface, EmptyModel) {
    const ReliefSurface surface(std::make_shared<const relief::ReliefModel>());
    EXPECT_TRUE(surface.empty());
    SurfaceEntry e;
    EXPECT_FALSE(surface.first_entry(Vec3(0, 0, 1), Vec3(0, 0, -1), 1e-6, e));
    const ReliefSurface null_model(nullptr);
    EXPECT_TRUE(null_model.empty());
}

TEST(ReliefSurface, DroppedCellsAreHolesWithWalls) {
    ImageF32 d(20, 20, 1, 30.0f);
    for (int y = 8; y < 12; ++y)
        for (int x = 8; x < 12; ++x) d(x, y) = std::numeric_limits<float>::infinity();
    d(0, 0) = 10.0f;  // some range for the height curve
    relief::ReliefParams p;
    p.width_mm = 19.0;
    p.invalid = relief::InvalidSamples::drop_cells;
    const auto model = std::make_shared<const relief::ReliefModel>(relief::ReliefModel::build(d, p));
    const ReliefSurface surface(model);
    EXPECT_NEAR(surface.height_mm(9.5, 9.5), 0.0, 1e-12);
    const double top = surface.height_mm(3.5, 9.5);
    EXPECT_GT(top, 20.0);
    // From inside the hole sideways toward its wall: the wall is entered, facing back.
    SurfaceEntry e;
    ASSERT_TRUE(surface.first_entry(Vec3(9.5, 9.5, 5.0), Vec3(4.0, 9.5, 5.0), 1e-6, e));
    EXPECT_NEAR(e.normal.x(), 1.0, 1e-12);
    EXPECT_NEAR(e.point_mm.x(), 7.0, 1e-9);  // the hole's cells span x ∈ [7, 12] mm
}

}  // namespace
}  // namespace videt::haptics
