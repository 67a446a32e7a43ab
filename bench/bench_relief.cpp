// Relief model: build time of a 640x480 model at step 1 (~612k triangles) and the cost of each
// haptic query. Input: teddy's ground-truth disparity (2 % unknown) resampled to 640x480.
// Targets (issue 4): build < 20 ms on one core, every query < 1 µs.
#include <benchmark/benchmark.h>

#include <cmath>

#include <fstream>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "videt/image_io.hpp"
#include "videt/relief/export.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/relief/render.hpp"

using namespace videt;
using namespace videt::relief;

namespace {

const ImageF32& vga_disparity() {
    static const ImageF32 map = [] {
        const std::string dir = std::string(VIDET_DATA_DIR) + "/stereo/teddy";
        const double scale = nlohmann::json::parse(std::ifstream(dir + "/scene.json")).at("gt_scale").get<double>();
        const ImageU8 gt = read_gray8(dir + "/gt.png");
        ImageF32 out(640, 480, 1);
        for (int y = 0; y < 480; ++y)
            for (int x = 0; x < 640; ++x) {
                const std::uint8_t v = gt(x * gt.width() / 640, y * gt.height() / 480);
                out(x, y) = v == 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(v / scale);
            }
        return out;
    }();
    return map;
}

const ReliefModel& vga_model() {
    static const ReliefModel model = ReliefModel::build(vga_disparity(), ReliefParams{});
    return model;
}

// Random points over the model (every query a cache miss away from the last), `above_lo`..`above_hi` mm above the surface.
std::vector<Vec3> near_surface_points(double above_lo, double above_hi) {
    const ReliefModel& m = vga_model();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(0.0, m.extent_x_mm()), uy(0.0, m.extent_y_mm()), uz(above_lo, above_hi);
    std::vector<Vec3> points(4096);
    for (Vec3& p : points) {
        const double x = ux(rng), y = uy(rng);
        p = Vec3(x, y, m.height_at(x, y).value() + uz(rng));
    }
    return points;
}

// A finger's path: 4096 points 0.05 mm apart on a Lissajous curve across the model (1 kHz at
// 50 mm/s), `above_lo`..`above_hi` mm above the surface. Consecutive queries touch
// neighbouring cells, as in the haptic loop.
std::vector<Vec3> finger_path(double above_lo, double above_hi) {
    const ReliefModel& m = vga_model();
    std::vector<Vec3> points;
    const double cx = 0.5 * m.extent_x_mm(), cy = 0.5 * m.extent_y_mm();
    double t = 0.0;
    Vec3 last(cx, cy, 0.0);
    while (points.size() < 4096) {
        t += 1e-5;
        const double x = cx + 0.45 * m.extent_x_mm() * std::sin(t), y = cy + 0.45 * m.extent_y_mm() * std::sin(1.3 * t);
        if (std::hypot(x - last.x(), y - last.y()) < 0.05) continue;
        const double above = above_lo + (above_hi - above_lo) * (0.5 + 0.5 * std::sin(37.0 * t));
        last = Vec3(x, y, m.height_at(x, y).value() + above);
        points.push_back(last);
    }
    return points;
}

void BM_BuildVga(benchmark::State& state) {
    ReliefParams p;
    p.mapping.kind = static_cast<HeightMapKind>(state.range(0));
    p.invalid = state.range(1) ? InvalidSamples::drop_cells : InvalidSamples::fill_background;
    state.SetLabel(std::string(to_string(p.mapping.kind)) + (state.range(1) ? ", drop" : ", fill"));
    const ImageF32& d = vga_disparity();
    std::int64_t triangles = 0;
    for (auto _ : state) {
        ReliefModel m = ReliefModel::build(d, p);
        triangles = m.stats().triangles;
        benchmark::DoNotOptimize(m);
    }
    state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_BuildVga)
    ->Args({static_cast<int>(HeightMapKind::linear), 0})
    ->Args({static_cast<int>(HeightMapKind::depth), 0})
    ->Args({static_cast<int>(HeightMapKind::compressed), 0})
    ->Args({static_cast<int>(HeightMapKind::linear), 1})
    ->Unit(benchmark::kMillisecond);

// The same into a recycled model (video: nothing allocated after the first frame).
void BM_RebuildVga(benchmark::State& state) {
    ReliefParams p;
    p.mapping.kind = static_cast<HeightMapKind>(state.range(0));
    state.SetLabel(to_string(p.mapping.kind));
    const ImageF32& d = vga_disparity();
    ReliefModel m = ReliefModel::build(d, p);
    for (auto _ : state) {
        m.rebuild(d, p);
        benchmark::DoNotOptimize(m);
    }
    state.counters["triangles"] = static_cast<double>(m.stats().triangles);
}
BENCHMARK(BM_RebuildVga)
    ->Arg(static_cast<int>(HeightMapKind::linear))
    ->Arg(static_cast<int>(HeightMapKind::compressed))
    ->Unit(benchmark::kMillisecond);

void BM_HeightAt(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = near_surface_points(0.0, 0.0);
    std::size_t k = 0;
    for (auto _ : state) {
        const Vec3& p = points[k++ & 4095];
        benchmark::DoNotOptimize(m.height_at(p.x(), p.y()));
    }
}
BENCHMARK(BM_HeightAt);

void BM_SampleAt(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = near_surface_points(0.0, 0.0);
    std::size_t k = 0;
    for (auto _ : state) {
        const Vec3& p = points[k++ & 4095];
        benchmark::DoNotOptimize(m.sample_at(p.x(), p.y()));
    }
}
BENCHMARK(BM_SampleAt);

// A point 0..1 mm above the surface (a finger in contact), search radius in mm as the argument.
void BM_ClosestPoint(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = near_surface_points(0.0, 1.0);
    const double radius = static_cast<double>(state.range(0));
    std::size_t k = 0;
    for (auto _ : state) benchmark::DoNotOptimize(m.closest_point(points[k++ & 4095], radius));
}
BENCHMARK(BM_ClosestPoint)->Arg(2)->Arg(10);

void BM_ClosestPointAlongPath(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = finger_path(0.0, 1.0);
    const double radius = static_cast<double>(state.range(0));
    std::size_t k = 0;
    for (auto _ : state) benchmark::DoNotOptimize(m.closest_point(points[k++ & 4095], radius));
}
BENCHMARK(BM_ClosestPointAlongPath)->Arg(2);

// Triangles within radius/4 mm of a point 0..0.25 mm above the surface (cells are 0.25 mm).
void BM_TrianglesWithin(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = near_surface_points(0.0, 0.25);
    const double radius = state.range(0) / 4.0;
    std::vector<int> out;
    out.reserve(1 << 16);
    std::size_t k = 0, found = 0;
    for (auto _ : state) {
        out.clear();
        found += m.triangles_within(points[k++ & 4095], radius, out);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["triangles/query"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TrianglesWithin)->Arg(1)->Arg(2)->Arg(4);

void BM_TrianglesWithinAlongPath(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = finger_path(0.0, 0.25);
    const double radius = state.range(0) / 4.0;
    std::vector<int> out;
    out.reserve(1 << 16);
    std::size_t k = 0, found = 0;
    for (auto _ : state) {
        out.clear();
        found += m.triangles_within(points[k++ & 4095], radius, out);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["triangles/query"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TrianglesWithinAlongPath)->Arg(1)->Arg(2)->Arg(4);

// One haptic tick's move: from 0.5 mm above the surface to 0.5 mm below it, 0.3 mm sideways.
void BM_FirstHit(benchmark::State& state) {
    const ReliefModel& m = vga_model();
    const auto points = near_surface_points(0.5, 0.5);
    const Vec3 move(0.3, -0.2, -1.0);
    std::size_t k = 0;
    for (auto _ : state) {
        const Vec3& p = points[k++ & 4095];
        benchmark::DoNotOptimize(m.first_hit(p, p + move));
    }
}
BENCHMARK(BM_FirstHit);

void BM_WriteStlVga(benchmark::State& state) {
    const std::string path = "/tmp/videt_bench_relief.stl";
    for (auto _ : state) benchmark::DoNotOptimize(write_relief(path, vga_model()));
    std::remove(path.c_str());
}
BENCHMARK(BM_WriteStlVga)->Unit(benchmark::kMillisecond);

void BM_Render800x600(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(render_relief(vga_model()));
}
BENCHMARK(BM_Render800x600)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
