// One haptic tick (sensors → position → proxy contact → tension distribution → PID → torques)
// on a 600k-triangle relief, for each device; and its parts. The thimble slides over the relief
// pressed 0.5 mm into it (contact every tick), moving 0.1 mm per tick (100 mm/s).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "videt/haptics/control/haptic_controller.hpp"
#include "videt/haptics/contact/relief_surface.hpp"
#include "videt/haptics/device/wire_geometry.hpp"

namespace videt::haptics {
namespace {

// 634 × 475 samples → 2 · 633 · 474 = 600,084 triangles, 160 × 120 mm: hills and steps.
std::shared_ptr<const relief::ReliefModel> big_relief() {
    static std::shared_ptr<const relief::ReliefModel> model = [] {
        ImageF32 d(634, 475, 1);
        for (int y = 0; y < d.height(); ++y)
            for (int x = 0; x < d.width(); ++x)
                d(x, y) = 20.0f + 8.0f * std::sin(x * 0.03f) * std::cos(y * 0.02f) + ((x / 40 + y / 40) % 3 == 0 ? 10.0f : 0.0f);
        relief::ReliefParams p;
        return std::make_shared<const relief::ReliefModel>(relief::ReliefModel::build(d, p));
    }();
    return model;
}

// Replays precomputed sensor readings of a thimble sliding over the surface.
class ReplayDevice final : public WireDevice {
public:
    ReplayDevice(const WireDeviceConfig& c, const Surface& surface) : config_(c) {
        const int n = 4096;
        readings_.resize(n);
        for (int k = 0; k < n; ++k) {
            const double t = k * 0.1;  // mm along the path
            const double x = 10.0 + std::fmod(t, 140.0), y = 20.0 + 80.0 * (0.5 + 0.5 * std::sin(t * 0.01));
            const Vec3 p(x, y, surface.height_mm(x, y) - 0.5);
            WireDirections u;
            wire_lengths_and_directions(c, p, readings_[k].length_mm, u);
            for (int w = 0; w < c.wire_count; ++w) readings_[k].tension_n[w] = 1.0;
            readings_[k].has_direction = c.wire_count == 1;
            readings_[k].wire1_direction = -u.col(0);
        }
    }
    const WireDeviceConfig& config() const override { return config_; }
    void read(DeviceReadings& out) override {
        out = readings_[next_];
        next_ = (next_ + 1) % readings_.size();
    }
    void write_torques(std::span<const double> torque_nm) override { benchmark::DoNotOptimize(torque_nm.data()); }

private:
    WireDeviceConfig config_;
    std::vector<DeviceReadings> readings_;
    std::size_t next_ = 0;
};

void BM_HapticTick(benchmark::State& state, const char* device) {
    const WireDeviceConfig c = default_device_config(device);
    const auto model = big_relief();
    const ReliefSurface surface(model);
    ReplayDevice dev(c, surface);
    HapticController ctl(c);
    ctl.set_surface(&surface);
    ctl.reset(Vec3(10, 60, 40));
    HapticTick tick;
    long long contact = 0;
    for (auto _ : state) {
        ctl.tick(dev, tick);
        contact += tick.contact;
        benchmark::DoNotOptimize(tick);
    }
    state.counters["triangles"] = static_cast<double>(model->stats().triangles);
    state.counters["contact_share"] = static_cast<double>(contact) / state.iterations();
}
BENCHMARK_CAPTURE(BM_HapticTick, one_wire, "one-wire");
BENCHMARK_CAPTURE(BM_HapticTick, three_wire, "three-wire");
BENCHMARK_CAPTURE(BM_HapticTick, four_wire, "four-wire");

void BM_ProxyUpdate(benchmark::State& state) {
    const ReliefSurface surface(big_relief());
    ProxyContact proxy;
    ProxyState s;
    proxy.reset(&surface, Vec3(10, 60, 40));
    double t = 0.0;
    for (auto _ : state) {
        t += 0.1;
        const double x = 10.0 + std::fmod(t, 140.0), y = 20.0 + 80.0 * (0.5 + 0.5 * std::sin(t * 0.01));
        proxy.update(&surface, Vec3(x, y, surface.height_mm(x, y) - 0.5), Vec3(100, 0, 0), s);
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_ProxyUpdate);

void BM_TensionDistribution(benchmark::State& state) {
    const WireDeviceConfig c = default_device_config(state.range(0) == 3 ? "three-wire" : "four-wire");
    TensionDistributor dist(c.wire_count, c.tension_min_n, c.tension_max_n);
    PerWire len{};
    WireDirections u;
    wire_lengths_and_directions(c, Vec3(80, 60, 15), len, u);
    TensionSolution sol;
    double a = 0.0;
    for (auto _ : state) {
        a += 0.37;
        dist.solve(u, Vec3(3.0 * std::sin(a), 2.0 * std::cos(a * 1.3), 1.0 + std::sin(a * 0.7)), sol);
        benchmark::DoNotOptimize(sol);
    }
}
BENCHMARK(BM_TensionDistribution)->Arg(3)->Arg(4);

}  // namespace
}  // namespace videt::haptics

BENCHMARK_MAIN();
