// ReliefModel::build: grid sampling, scaling to the requested size, the disparity → height
// mappings (checked against the formulas written out here), filling or dropping invalid
// samples, triangle layout and orientation.
#include "videt/relief/relief_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "relief_support.hpp"
#include "videt/error.hpp"

using namespace videt;
using namespace videt::relief;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

bool valid(float d) { return d >= 0.0f && d < kInf; }

// Min and max of the valid samples on the grid of `step`.
void sampled_range(const ImageF32& d, int step, double& lo, double& hi) {
    lo = 1e300, hi = -1e300;
    for (int j = 0; j <= (d.height() - 1) / step; ++j)
        for (int i = 0; i <= (d.width() - 1) / step; ++i) {
            const float v = d(i * step, j * step);
            if (valid(v)) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
        }
}

// The mappings as documented in height_mapping.hpp.
double expected_height(HeightMapKind kind, double d, double lo, double hi, double h_mm, double k) {
    double t = 0;
    switch (kind) {
        case HeightMapKind::linear: t = (d - lo) / (hi - lo); break;
        case HeightMapKind::depth: t = (1.0 / lo - 1.0 / d) / (1.0 / lo - 1.0 / hi); break;
        case HeightMapKind::compressed: t = std::log(1.0 + k * (d - lo) / (hi - lo)) / std::log(1.0 + k); break;
    }
    return h_mm * std::clamp(t, 0.0, 1.0);
}

}  // namespace

TEST(ReliefModel, BoundingBoxIsTheRequestedSize) {
    const ImageF32 d = relief_test::load_gt_disparity("teddy");
    for (const int step : {1, 3, 7}) {
        for (const auto& [w, h] : {std::pair{160.0, 30.0}, std::pair{120.0, 12.5}}) {
            ReliefParams p;
            p.step_px = step;
            p.width_mm = w;
            p.height_mm = h;
            const ReliefModel m = ReliefModel::build(d, p);
            ASSERT_FALSE(m.empty());
            const Bounds& b = m.bounds();
            EXPECT_NEAR(b.min_mm.x(), 0.0, 0.1);
            EXPECT_NEAR(b.max_mm.x(), w, 0.1) << "step " << step;
            EXPECT_NEAR(b.min_mm.z(), 0.0, 0.1);
            EXPECT_NEAR(b.max_mm.z(), h, 0.1);
            EXPECT_NEAR(b.min_mm.y(), 0.0, 0.1);
            // y follows the image's aspect ratio at the grid spacing.
            EXPECT_NEAR(b.max_mm.y(), w * ((d.height() - 1) / step) / ((d.width() - 1) / step), 1e-9);
            EXPECT_EQ(m.columns(), (d.width() - 1) / step + 1);
            EXPECT_EQ(m.rows(), (d.height() - 1) / step + 1);
            EXPECT_DOUBLE_EQ(m.extent_x_mm(), w);
        }
    }
}

TEST(ReliefModel, EveryVertexHeightIsTheMappingOfItsDisparity) {
    for (const char* scene : {"teddy", "cones"}) {
        const ImageF32 d = relief_test::load_gt_disparity(scene);
        for (const HeightMapKind kind : {HeightMapKind::linear, HeightMapKind::depth, HeightMapKind::compressed}) {
            ReliefParams p;
            p.step_px = 2;
            p.height_mm = 25.0;
            p.mapping.kind = kind;
            p.mapping.compression = 6.0;
            const ReliefModel m = ReliefModel::build(d, p);
            double lo, hi;
            sampled_range(d, p.step_px, lo, hi);
            EXPECT_DOUBLE_EQ(m.height_curve().disparity_min_px(), lo);
            EXPECT_DOUBLE_EQ(m.height_curve().disparity_max_px(), hi);
            int checked = 0;
            for (int j = 0; j < m.rows(); ++j) {
                for (int i = 0; i < m.columns(); ++i) {
                    const float disparity = d(i * p.step_px, j * p.step_px);
                    if (!valid(disparity)) continue;
                    EXPECT_FLOAT_EQ(m.vertex_disparity_px(i, j), disparity);
                    ASSERT_NEAR(m.vertex_height_mm(i, j), expected_height(kind, disparity, lo, hi, 25.0, 6.0), 1e-4)
                        << scene << " " << to_string(kind) << " vertex " << i << "," << j;
                    ++checked;
                }
            }
            EXPECT_GT(checked, m.columns() * m.rows() * 9 / 10);
        }
    }
}

TEST(ReliefModel, NearerIsHigherForEveryMapping) {
    for (const HeightMapKind kind : {HeightMapKind::linear, HeightMapKind::depth, HeightMapKind::compressed}) {
        const HeightCurve curve(kind, 10.0, 50.0, 30.0, 4.0);
        float previous = -1.0f;
        for (float disparity = 10.0f; disparity <= 50.0f; disparity += 0.25f) {
            const float h = curve.height_mm(disparity);
            EXPECT_GT(h, previous) << to_string(kind) << " at " << disparity;
            previous = h;
        }
        EXPECT_FLOAT_EQ(curve.height_mm(10.0f), 0.0f);
        EXPECT_FLOAT_EQ(curve.height_mm(50.0f), 30.0f);
        EXPECT_FLOAT_EQ(curve.height_mm(5.0f), 0.0f);    // clamped below the range
        EXPECT_FLOAT_EQ(curve.height_mm(80.0f), 30.0f);  // and above
    }
    // The compressed curve lifts the middle of the range above the linear one.
    EXPECT_GT(HeightCurve(HeightMapKind::compressed, 10, 50, 30, 4).height_mm(30.0f),
              HeightCurve(HeightMapKind::linear, 10, 50, 30).height_mm(30.0f));
}

TEST(ReliefModel, FixedDisparityRangeIsUsedAndClamped) {
    ImageF32 d(5, 3, 1, 30.0f);
    d(0, 0) = 10.0f;  // below the fixed range
    d(4, 2) = 60.0f;  // above it
    ReliefParams p;
    p.mapping.fixed_range = true;
    p.mapping.disparity_min_px = 20.0;
    p.mapping.disparity_max_px = 40.0;
    p.height_mm = 10.0;
    const ReliefModel m = ReliefModel::build(d, p);
    EXPECT_NEAR(m.vertex_height_mm(2, 1), 5.0, 1e-6);
    EXPECT_NEAR(m.vertex_height_mm(0, 0), 0.0, 1e-6);
    EXPECT_NEAR(m.vertex_height_mm(4, 2), 10.0, 1e-6);
}

TEST(ReliefModel, FillsInvalidSamplesFromTheBackgroundSide) {
    ImageF32 d(6, 4, 1, 20.0f);
    // Row 0: a hole between near (30) and far (10): filled with the far value.
    d(0, 0) = 30.0f, d(1, 0) = kInf, d(2, 0) = std::nanf(""), d(3, 0) = 10.0f;
    // Row 1: a hole at the left edge: only the right neighbour exists.
    d(0, 1) = kInf, d(1, 1) = -1.0f, d(2, 1) = 25.0f;
    // Row 2: entirely invalid: filled along the columns from the smaller of rows 1 and 3.
    for (int x = 0; x < 6; ++x) d(x, 2) = kInf;
    d(4, 3) = 5.0f;
    const ReliefModel m = ReliefModel::build(d, ReliefParams{});
    const ReliefStats& s = m.stats();
    EXPECT_EQ(s.samples, 24);
    EXPECT_EQ(s.invalid_samples, 2 + 2 + 6);
    EXPECT_EQ(s.filled_samples, s.invalid_samples);
    EXPECT_EQ(s.dropped_cells, 0);
    EXPECT_EQ(s.triangles, 2 * 5 * 3);
    EXPECT_EQ(s.vertices, 24);
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(1, 0), 10.0f);
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(2, 0), 10.0f);
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(0, 1), 25.0f);
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(1, 1), 25.0f);
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(0, 2), 20.0f);  // min(row 1: 25, row 3: 20)
    EXPECT_FLOAT_EQ(m.vertex_disparity_px(4, 2), 5.0f);   // min(row 1: 20, row 3: 5)
}

TEST(ReliefModel, DropsCellsWithAnInvalidCornerAndSaysSo) {
    ImageF32 d(6, 5, 1, 20.0f);
    d(2, 2) = kInf;  // an interior sample: its 4 cells go
    d(5, 0) = kInf;  // a corner sample: 1 cell
    ReliefParams p;
    p.invalid = InvalidSamples::drop_cells;
    const ReliefModel m = ReliefModel::build(d, p);
    const ReliefStats& s = m.stats();
    EXPECT_EQ(s.invalid_samples, 2);
    EXPECT_EQ(s.filled_samples, 0);
    EXPECT_EQ(s.dropped_cells, 5);
    EXPECT_EQ(s.triangles, 2 * (5 * 4 - 5));
    EXPECT_EQ(s.vertices, 30 - 2);
    EXPECT_FALSE(m.cell_valid(1, 1));
    EXPECT_FALSE(m.cell_valid(2, 2));
    EXPECT_FALSE(m.cell_valid(4, 0));
    EXPECT_TRUE(m.cell_valid(0, 0));
    EXPECT_FALSE(m.vertex_valid(2, 2));
    const double s_mm = m.spacing_mm();
    EXPECT_FALSE(m.height_at(2.0 * s_mm, (4 - 2) * s_mm + 0.1).has_value());  // over a dropped cell
    EXPECT_TRUE(m.height_at(0.5 * s_mm, 3.5 * s_mm).has_value());

    // On real data: the dropped cells are exactly those with an invalid corner.
    const ImageF32 gt = relief_test::load_gt_disparity("teddy");
    const ReliefModel t = ReliefModel::build(gt, p);
    std::int64_t expected = 0, invalid = 0;
    for (int y = 0; y < gt.height(); ++y)
        for (int x = 0; x < gt.width(); ++x) invalid += !valid(gt(x, y));
    for (int y = 0; y + 1 < gt.height(); ++y)
        for (int x = 0; x + 1 < gt.width(); ++x)
            expected += !(valid(gt(x, y)) && valid(gt(x + 1, y)) && valid(gt(x, y + 1)) && valid(gt(x + 1, y + 1)));
    EXPECT_EQ(t.stats().invalid_samples, invalid);
    EXPECT_EQ(t.stats().dropped_cells, expected);
    EXPECT_GT(expected, 0);
}

TEST(ReliefModel, TrianglesAreCounterClockwiseWithUnitUpwardNormals) {
    ReliefParams p;
    p.step_px = 5;
    const ReliefModel m = ReliefModel::build(relief_test::load_gt_disparity("cones"), p);
    for (int t = 0; t < m.triangle_slots(); ++t) {
        if (!m.triangle_valid(t)) continue;
        const Triangle tri = m.triangle(t);
        const Vec3 n = (tri.vertex_mm[1] - tri.vertex_mm[0]).cross(tri.vertex_mm[2] - tri.vertex_mm[0]);
        ASSERT_GT(n.z(), 0.0) << "triangle " << t;
        EXPECT_NEAR((n.normalized() - tri.normal).norm(), 0.0, 1e-12);
    }
    for (int j = 0; j < m.rows(); ++j)
        for (int i = 0; i < m.columns(); ++i) {
            EXPECT_NEAR(m.vertex_normal(i, j).norm(), 1.0, 1e-6);
            EXPECT_GT(m.vertex_normal(i, j).z(), 0.0);
        }
}

TEST(ReliefModel, TriangleSlotsFollowTheDocumentedLayout) {
    ImageF32 d(4, 3, 1);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) d(x, y) = 10.0f + x + 4 * y;
    const ReliefModel m = ReliefModel::build(d, ReliefParams{});
    ASSERT_EQ(m.triangle_slots(), 2 * 3 * 2);
    const int i = 1, j = 1, c = j * 3 + i;
    const Triangle upper = m.triangle(2 * c), lower = m.triangle(2 * c + 1);
    EXPECT_EQ(upper.vertex_mm[0], m.vertex_mm(i, j));
    EXPECT_EQ(upper.vertex_mm[1], m.vertex_mm(i + 1, j + 1));
    EXPECT_EQ(upper.vertex_mm[2], m.vertex_mm(i + 1, j));
    EXPECT_EQ(lower.vertex_mm[0], m.vertex_mm(i, j));
    EXPECT_EQ(lower.vertex_mm[1], m.vertex_mm(i, j + 1));
    EXPECT_EQ(lower.vertex_mm[2], m.vertex_mm(i + 1, j + 1));
    // Image row 0 is the top: highest y.
    EXPECT_DOUBLE_EQ(m.vertex_mm(0, 0).y(), m.extent_y_mm());
    EXPECT_DOUBLE_EQ(m.vertex_mm(0, 2).y(), 0.0);
}

TEST(ReliefModel, NoValidDisparityGivesAnEmptyModel) {
    const ReliefModel m = ReliefModel::build(ImageF32(8, 6, 1, kInf), ReliefParams{});
    EXPECT_TRUE(m.empty());
    EXPECT_EQ(m.stats().invalid_samples, 48);
    EXPECT_FALSE(m.height_at(1.0, 1.0).has_value());
    EXPECT_FALSE(m.closest_point(Vec3(1, 1, 1), 100.0).has_value());
    std::vector<int> out;
    EXPECT_EQ(m.triangles_within(Vec3(1, 1, 1), 100.0, out), 0);
    EXPECT_FALSE(m.first_hit(Vec3(1, 1, 10), Vec3(1, 1, -10)).has_value());
    EXPECT_TRUE(ReliefModel().empty());
}

TEST(ReliefModel, BadParametersThrowNamingTheParameter) {
    const ImageF32 d(10, 10, 1, 5.0f);
    auto message = [&](ReliefParams p, const ImageF32& map) {
        try {
            ReliefModel::build(map, p);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    ReliefParams p;
    p.step_px = 0;
    EXPECT_NE(message(p, d).find("ReliefParams::step_px"), std::string::npos);
    p = {};
    p.width_mm = -1;
    EXPECT_NE(message(p, d).find("ReliefParams::width_mm"), std::string::npos);
    p = {};
    p.height_mm = std::nan("");
    EXPECT_NE(message(p, d).find("ReliefParams::height_mm"), std::string::npos);
    p = {};
    p.mapping.compression = 0;
    EXPECT_NE(message(p, d).find("HeightMapOptions::compression"), std::string::npos);
    p = {};
    p.mapping.fixed_range = true;
    p.mapping.disparity_min_px = 5, p.mapping.disparity_max_px = 5;
    EXPECT_NE(message(p, d).find("HeightMapOptions::disparity_range"), std::string::npos);
    p = {};
    p.step_px = 10;
    EXPECT_NE(message(p, d).find("too small"), std::string::npos);
    EXPECT_NE(message(ReliefParams{}, ImageF32(10, 10, 3)).find("1 channel"), std::string::npos);
    EXPECT_THROW(parse_height_map_kind("cubic"), Error);
    EXPECT_EQ(parse_height_map_kind("depth"), HeightMapKind::depth);
}

TEST(ReliefModel, RebuildEqualsBuildAndKeepsTheModelOnError) {
    const ImageF32 teddy = relief_test::load_gt_disparity("teddy");
    const ImageF32 cones = relief_test::load_gt_disparity("cones");
    ReliefParams p;
    p.step_px = 4;
    ReliefModel m = ReliefModel::build(teddy, p);
    p.invalid = InvalidSamples::drop_cells;
    m.rebuild(cones, p);  // same size, other data and options
    const ReliefModel fresh = ReliefModel::build(cones, p);
    EXPECT_EQ(m.stats().triangles, fresh.stats().triangles);
    EXPECT_EQ(m.stats().dropped_cells, fresh.stats().dropped_cells);
    EXPECT_EQ(m.bounds().max_mm, fresh.bounds().max_mm);
    for (int j = 0; j < m.rows(); ++j)
        for (int i = 0; i < m.columns(); ++i) {
            const double a = m.vertex_height_mm(i, j), b = fresh.vertex_height_mm(i, j);
            ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b)));
        }
    p.step_px = 1;
    m.rebuild(ImageF32(20, 10, 1, 3.0f), p);  // another size
    EXPECT_EQ(m.columns(), 20);
    EXPECT_EQ(m.stats().triangles, 2 * 19 * 9);
    p.width_mm = -1;
    EXPECT_THROW(m.rebuild(teddy, p), Error);
    EXPECT_EQ(m.columns(), 20);  // unchanged
    EXPECT_EQ(m.stats().triangles, 2 * 19 * 9);
}

// relief_extents gives the built model's extents, bit for bit, without building it: over sizes
// whose last step is whole or not, steps, widths and aspect ratios (a flat map: the extents do
// not depend on the heights); and it refuses what build refuses.
TEST(ReliefExtents, EqualTheBuiltModelsExtentsExactly) {
    const int sizes[][2] = {{2, 2}, {10, 7}, {64, 48}, {321, 239}, {640, 480}, {161, 1200}, {1280, 720}};
    for (const auto& size : sizes)
        for (const int step : {1, 2, 3, 7})
            for (const double width_mm : {160.0, 100.0, 33.3, 250.75}) {
                const int w = size[0], h = size[1];
                if ((w - 1) / step < 1 || (h - 1) / step < 1) continue;
                ReliefParams p;
                p.step_px = step;
                p.width_mm = width_mm;
                const ReliefModel model = ReliefModel::build(ImageF32(w, h, 1, 10.0f), p);
                const ReliefExtents e = relief_extents(p, w, h);
                EXPECT_EQ(e.x_mm, model.extent_x_mm()) << w << "x" << h << " step " << step << " width " << width_mm;
                EXPECT_EQ(e.y_mm, model.extent_y_mm()) << w << "x" << h << " step " << step << " width " << width_mm;
            }
    ReliefParams p;
    p.step_px = 10;
    EXPECT_THROW(relief_extents(p, 10, 10), Error);
    p = {};
    p.width_mm = 0;
    EXPECT_THROW(relief_extents(p, 100, 100), Error);
    EXPECT_THROW(relief_extents(ReliefParams{}, 4000, 4000), Error);  // over kMaxReliefGridPoints
}
