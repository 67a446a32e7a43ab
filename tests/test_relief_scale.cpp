// A metric relief (height_mapping.hpp, HeightMapOptions::depth_scale): with the pair's f·B, the
// depth mapping gives the scene's depth at a stated scale, in the library and in `videt relief`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/relief_model.hpp"

using namespace videt;
using namespace videt::test;

namespace {

constexpr double kFocalBaseline = 40000.0;  // px·mm: d = 40 px at 1 m, 20 px at 2 m

// Three planes side by side: 2000 mm (d 20), 1250 mm (d 32) and 1000 mm (d 40).
ImageF32 three_planes() {
    ImageF32 d(30, 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 30; ++x) d(x, y) = x < 10 ? 20.0f : x < 20 ? 32.0f : 40.0f;
    return d;
}

relief::ReliefParams metric(double scale, double range_mm) {
    relief::ReliefParams p;
    p.mapping.kind = relief::HeightMapKind::depth;
    p.mapping.focal_baseline_px_mm = kFocalBaseline;
    p.mapping.depth_scale = scale;
    p.mapping.depth_range_mm = range_mm;
    return p;
}

}  // namespace

TEST(ReliefScale, HeightsAreTheScenesDepthAtTheStatedScale) {
    const relief::ReliefModel m = relief::ReliefModel::build(three_planes(), metric(1.0 / 20, 0.0));
    // 1:20 of depth behind the farthest point (2000 mm): 0, 37.5 and 50 mm.
    EXPECT_NEAR(m.vertex_height_mm(5, 5), 0.0, 1e-3);
    EXPECT_NEAR(m.vertex_height_mm(15, 5), (2000.0 - 1250.0) / 20, 1e-3);
    EXPECT_NEAR(m.vertex_height_mm(25, 5), (2000.0 - 1000.0) / 20, 1e-3);
    EXPECT_NEAR(m.height_curve().height_range_mm(), 50.0, 1e-9);
    // Twice the f·B, twice the depths: the heights follow.
    relief::ReliefParams twice = metric(1.0 / 20, 0.0);
    twice.mapping.focal_baseline_px_mm = 2 * kFocalBaseline;
    EXPECT_NEAR(relief::ReliefModel::build(three_planes(), twice).vertex_height_mm(25, 5), 100.0, 1e-3);
}

TEST(ReliefScale, ADepthRangeKeepsThatMuchBehindTheNearestPoint) {
    // 1:20, 500 mm behind the nearest (1000 mm): 1250 mm stands 12.5 mm, 2000 mm is flat.
    const relief::ReliefModel m = relief::ReliefModel::build(three_planes(), metric(1.0 / 20, 500.0));
    EXPECT_NEAR(m.vertex_height_mm(5, 5), 0.0, 1e-3);
    EXPECT_NEAR(m.vertex_height_mm(15, 5), 12.5, 1e-3);
    EXPECT_NEAR(m.vertex_height_mm(25, 5), 25.0, 1e-3);
}

TEST(ReliefScale, AScaleNeedsTheDepthMappingAndFocalBaseline) {
    relief::ReliefParams p = metric(1.0 / 20, 0.0);
    p.mapping.kind = relief::HeightMapKind::linear;
    EXPECT_THROW(p.validate(), ParameterError);
    p = metric(1.0 / 20, 0.0);
    p.mapping.focal_baseline_px_mm = 0.0;
    EXPECT_THROW(p.validate(), ParameterError);
    p = metric(1.0 / 20, -1.0);
    EXPECT_THROW(p.validate(), ParameterError);
}

TEST(ReliefScale, ReliefCliBuildsAMetricModelFromTheFocalBaseline) {
    const ScratchDir scratch;
    write_pfm(scratch / "d.pfm", three_planes());
    CliResult r = run_cli("relief " + scratch / "d.pfm" + " -o " + scratch / "m.ply" +
                              " --map depth --focal-baseline 40000 --depth-scale 20 --json",
                          scratch.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["mapping"]["height_mm"].get<double>(), 50.0, 1e-9);
    EXPECT_NEAR(j["bbox_mm"]["max"][2].get<double>(), 50.0, 1e-3);
    EXPECT_NEAR(j["mapping"]["depth_range_mm"][0].get<double>(), 1000.0, 1e-6);
    r = run_cli("relief " + scratch / "d.pfm" + " -o " + scratch / "m2.ply" + " --map linear --focal-baseline 40000 --depth-scale 20",
                scratch.path());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("--depth-scale: needs the depth mapping"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(scratch / "m2.ply"));
}
