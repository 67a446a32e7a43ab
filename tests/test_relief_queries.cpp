// The haptic queries against brute force over every triangle, on random points around real
// relief models (teddy and cones ground truth; filled and with dropped cells). The brute-force
// geometry here is written independently of the library's (plane projection + edge distances,
// plane crossing + same-side tests).
#include "videt/relief/relief_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "relief_support.hpp"

using namespace videt;
using namespace videt::relief;

namespace {

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

// Distance from p to triangle abc: to its plane if the foot falls inside, else to the nearest edge.
double point_triangle_distance(const Vec3& p, const Triangle& tri) {
    const Vec3 &a = tri.vertex_mm[0], &b = tri.vertex_mm[1], &c = tri.vertex_mm[2];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const Vec3 foot = p - n * (p - a).dot(n);
    const bool inside = (b - a).cross(foot - a).dot(n) >= 0 && (c - b).cross(foot - b).dot(n) >= 0 &&
                        (a - c).cross(foot - c).dot(n) >= 0;
    if (inside) return std::abs((p - a).dot(n));
    return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
}

// Parameter t ∈ [0, 1] where segment from→to crosses triangle, or −1.
double segment_crossing(const Vec3& from, const Vec3& to, const Triangle& tri) {
    const Vec3 &a = tri.vertex_mm[0], &b = tri.vertex_mm[1], &c = tri.vertex_mm[2];
    const Vec3 n = (b - a).cross(c - a);
    const double da = (from - a).dot(n), db = (to - a).dot(n);
    if ((da > 0 && db > 0) || (da < 0 && db < 0) || da == db) return -1.0;
    const double t = da / (da - db);
    const Vec3 q = from + t * (to - from);
    const double e = -1e-9 * n.squaredNorm();
    if ((b - a).cross(q - a).dot(n) < e || (c - b).cross(q - b).dot(n) < e || (a - c).cross(q - c).dot(n) < e) return -1.0;
    return t;
}

// Height under (x, y) by testing every valid triangle's xy projection.
std::optional<double> brute_height(const ReliefModel& m, double x, double y, int* which = nullptr) {
    for (int t = 0; t < m.triangle_slots(); ++t) {
        if (!m.triangle_valid(t)) continue;
        const Triangle tri = m.triangle(t);
        const Vec3 &a = tri.vertex_mm[0], &b = tri.vertex_mm[1], &c = tri.vertex_mm[2];
        const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        const double u = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double v = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12) continue;
        if (which) *which = t;
        return a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z());
    }
    return std::nullopt;
}

struct Case {
    const char* scene;
    int step;
    InvalidSamples invalid;
};

class ReliefQueries : public ::testing::TestWithParam<Case> {
protected:
    void SetUp() override {
        ReliefParams p;
        p.step_px = GetParam().step;
        p.invalid = GetParam().invalid;
        model_ = ReliefModel::build(relief_test::load_gt_disparity(GetParam().scene), p);
        ASSERT_FALSE(model_.empty());
        if (GetParam().invalid == InvalidSamples::drop_cells) {
            ASSERT_GT(model_.stats().dropped_cells, 0);
        }
    }
    // A random point over (and a little beyond) the model, near the surface.
    Vec3 random_point(double below_mm, double above_mm) {
        std::uniform_real_distribution<double> ux(-2.0, model_.extent_x_mm() + 2.0), uy(-2.0, model_.extent_y_mm() + 2.0);
        std::uniform_real_distribution<double> uz(-below_mm, above_mm);
        const double x = ux(rng_), y = uy(rng_);
        const double base = model_.height_at(x, y).value_or(15.0);
        return Vec3(x, y, base + uz(rng_));
    }
    ReliefModel model_;
    std::mt19937 rng_{20240613};
};

}  // namespace

TEST_P(ReliefQueries, HeightAndNormalEqualBruteForce) {
    int found = 0;
    for (int k = 0; k < 400; ++k) {
        const Vec3 p = random_point(0, 0);
        int brute_triangle = -1;
        const auto expected = brute_height(model_, p.x(), p.y(), &brute_triangle);
        const auto got = model_.height_at(p.x(), p.y());
        const auto sample = model_.sample_at(p.x(), p.y());
        ASSERT_EQ(got.has_value(), expected.has_value()) << p.transpose();
        ASSERT_EQ(sample.has_value(), expected.has_value());
        if (!expected) continue;
        ++found;
        EXPECT_NEAR(*got, *expected, 1e-9);
        EXPECT_NEAR(sample->height_mm, *expected, 1e-9);
        EXPECT_EQ(sample->triangle, brute_triangle);
        EXPECT_NEAR((sample->normal - model_.triangle(brute_triangle).normal).norm(), 0.0, 1e-12);
        EXPECT_NEAR(sample->smooth_normal.norm(), 1.0, 1e-9);
        EXPECT_GT(sample->smooth_normal.z(), 0.0);
    }
    EXPECT_GT(found, 300);
}

TEST_P(ReliefQueries, ClosestPointEqualsBruteForce) {
    int found = 0;
    for (int k = 0; k < 150; ++k) {
        const Vec3 p = random_point(2.0, 4.0);
        const double radius = k % 3 == 0 ? 0.7 : (k % 3 == 1 ? 3.0 : 8.0);
        double best = 1e300;
        for (int t = 0; t < model_.triangle_slots(); ++t)
            if (model_.triangle_valid(t)) best = std::min(best, point_triangle_distance(p, model_.triangle(t)));
        const auto got = model_.closest_point(p, radius);
        if (best > radius + 1e-9) {
            EXPECT_FALSE(got.has_value()) << p.transpose() << " r " << radius;
            continue;
        }
        if (best > radius - 1e-9) continue;  // on the search boundary: either answer is right
        ASSERT_TRUE(got.has_value()) << p.transpose() << " r " << radius;
        ++found;
        EXPECT_NEAR(got->distance_mm, best, 1e-9);
        EXPECT_NEAR((got->point_mm - p).norm(), got->distance_mm, 1e-9);
        const Triangle tri = model_.triangle(got->triangle);
        EXPECT_NEAR(point_triangle_distance(got->point_mm, tri), 0.0, 1e-9);  // it lies on its triangle
        EXPECT_NEAR((got->normal - tri.normal).norm(), 0.0, 1e-12);
    }
    EXPECT_GT(found, 60);
}

TEST_P(ReliefQueries, TrianglesWithinRadiusEqualBruteForce) {
    std::vector<int> got;
    for (int k = 0; k < 60; ++k) {
        const Vec3 p = random_point(1.0, 3.0);
        const double radius = 0.5 + 0.1 * k;
        got.clear();
        const int n = model_.triangles_within(p, radius, got);
        EXPECT_EQ(n, static_cast<int>(got.size()));
        const std::set<int> got_set(got.begin(), got.end());
        EXPECT_EQ(got_set.size(), got.size()) << "duplicates";
        std::set<int> expected;
        for (int t = 0; t < model_.triangle_slots(); ++t) {
            if (!model_.triangle_valid(t)) continue;
            const double d = point_triangle_distance(p, model_.triangle(t));
            if (std::abs(d - radius) < 1e-9) {  // on the boundary: accept either way
                if (got_set.count(t)) expected.insert(t);
                continue;
            }
            if (d <= radius) expected.insert(t);
        }
        EXPECT_EQ(got_set, expected) << p.transpose() << " r " << radius;
    }
}

TEST_P(ReliefQueries, FirstHitEqualsBruteForce) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int hits = 0;
    for (int k = 0; k < 200; ++k) {
        // Half probe downward from above the surface (the god-object's move), half go anywhere.
        const Vec3 from = random_point(-1.0, 6.0);
        Vec3 to = k % 2 ? random_point(3.0, 0.0) : random_point(5.0, 5.0);
        if (k % 2) to.head<2>() = from.head<2>() + Vec3(unit(rng_), unit(rng_), 0).head<2>() * 4.0;
        double best = 2.0;
        for (int t = 0; t < model_.triangle_slots(); ++t) {
            if (!model_.triangle_valid(t)) continue;
            const double tt = segment_crossing(from, to, model_.triangle(t));
            if (tt >= 0 && tt < best) best = tt;
        }
        const auto got = model_.first_hit(from, to);
        if (best > 1.0) {
            EXPECT_FALSE(got.has_value()) << from.transpose() << " -> " << to.transpose();
            continue;
        }
        ASSERT_TRUE(got.has_value()) << from.transpose() << " -> " << to.transpose();
        ++hits;
        EXPECT_NEAR(got->distance_mm, best * (to - from).norm(), 1e-7);
        EXPECT_NEAR((got->point_mm - (from + best * (to - from))).norm(), 0.0, 1e-7);
        EXPECT_NEAR(point_triangle_distance(got->point_mm, model_.triangle(got->triangle)), 0.0, 1e-7);
    }
    EXPECT_GT(hits, 60);
}

TEST_P(ReliefQueries, VerticalSegmentHitsTheHeightUnderIt) {
    for (int k = 0; k < 200; ++k) {
        const Vec3 p = random_point(0, 0);
        const auto h = model_.height_at(p.x(), p.y());
        const auto hit = model_.first_hit(Vec3(p.x(), p.y(), 100.0), Vec3(p.x(), p.y(), -100.0));
        ASSERT_EQ(hit.has_value(), h.has_value());
        if (h) {
            EXPECT_NEAR(hit->point_mm.z(), *h, 1e-9);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(RealScenes, ReliefQueries,
                         ::testing::Values(Case{"teddy", 9, InvalidSamples::fill_background},
                                           Case{"teddy", 7, InvalidSamples::drop_cells},
                                           Case{"cones", 8, InvalidSamples::fill_background}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             return std::string(info.param.scene) + "_step" + std::to_string(info.param.step) +
                                    (info.param.invalid == InvalidSamples::drop_cells ? "_drop" : "_fill");
                         });
