// The over-tension cut-out, through the whole haptic chain: the monitor trips on sustained excess
// tension or force rate (not on a single noisy reading), holds the wires at minimum tension for
// its hold time, then lets forces ramp in again; a simulated plant that goes non-finite stops the
// run; and a finger driven hard into a surface keeps the cables' true tension within
// tension_max_n plus the monitor's margin on every device, any excursion reported.
// (The physical ranges of a device description are tested with the others in test_wire_geometry.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "videt/error.hpp"
#include "videt/haptics/contact/surface.hpp"
#include "videt/haptics/control/tension_monitor.hpp"
#include "videt/haptics/device/wire_device_config.hpp"
#include "videt/haptics/session/explore_session.hpp"

namespace videt::haptics {
namespace {

PerWire tensions(double t) {
    PerWire p{};
    p.fill(t);
    return p;
}

TEST(TensionMonitor, TripsOnSustainedOverTensionOnly) {
    TensionMonitorParams p;  // 2 N over 20 N, for 3 ms; hold 250 ms
    TensionMonitor m(p, 3, 20.0, 1e-3);
    const Vec3 f(0, 0, 1);
    // Two ticks over the trip level, then back: no trip.
    EXPECT_FALSE(m.update(tensions(23.0), f));
    EXPECT_FALSE(m.update(tensions(23.0), f));
    EXPECT_FALSE(m.update(tensions(10.0), f));
    EXPECT_EQ(m.trips(), 0);
    // Just under the trip level for a long time: no trip.
    for (int k = 0; k < 100; ++k) EXPECT_FALSE(m.update(tensions(21.9), f));
    // Three ticks over it: tripped on the third, held for 250 ticks in all.
    EXPECT_FALSE(m.update(tensions(22.5), f));
    EXPECT_FALSE(m.update(tensions(22.5), f));
    EXPECT_TRUE(m.update(tensions(22.5), f));
    EXPECT_EQ(m.trips(), 1);
    int held = 1;
    while (m.update(tensions(1.0), f)) ++held;
    EXPECT_EQ(held, 250);
    EXPECT_EQ(m.trips(), 1);
}

TEST(TensionMonitor, TripsOnForceRateAndOnNonFiniteReadings) {
    TensionMonitor m(TensionMonitorParams{}, 3, 20.0, 1e-3);
    // 2.5 N per 1 ms tick = 2500 N/s > 2000 N/s, three ticks running.
    Vec3 f = Vec3::Zero();
    bool tripped = false;
    for (int k = 0; k < 4 && !tripped; ++k) {
        tripped = m.update(tensions(5.0), f);
        f.z() += 2.5;
    }
    EXPECT_TRUE(tripped);
    EXPECT_EQ(m.trips(), 1);
    TensionMonitor n(TensionMonitorParams{}, 3, 20.0, 1e-3);
    PerWire bad = tensions(1.0);
    bad[1] = std::nan("");
    EXPECT_FALSE(n.update(bad, Vec3::Zero()));
    EXPECT_FALSE(n.update(bad, Vec3::Zero()));
    EXPECT_TRUE(n.update(bad, Vec3::Zero()));
}

// The finger pushed hard (5 N) into a plane and moved at the fastest hand speed allowed, on each
// device: the cables' true tension stays within tension_max_n plus the monitor's margin, or the
// run reports the trips it made; the simulation stays finite.
TEST(TensionMonitor, HardPushAtTheFastestHandSpeedStaysInBounds) {
    const PlaneSurface plane(15.0);
    const ExplorationPath path = ExplorationPath::raster(20, 20, 140, 100, 20);
    for (const char* name : {"one-wire", "three-wire", "four-wire"}) {
        SCOPED_TRACE(name);
        const WireDeviceConfig d = default_device_config(name);
        ExploreOptions o;
        o.seconds = 4.0;
        o.user.speed_mm_s = kMaxHandSpeedMmS;
        o.user.push_n = 5.0;
        ExploreSession session(d, plane, path, o);
        const ExploreMetrics m = session.run(nullptr);
        const double limit = d.tension_max_n + TensionMonitorParams{}.over_tension_margin_n;
        EXPECT_TRUE(std::isfinite(m.true_tension_max_n));
        EXPECT_LE(m.true_tension_max_n, limit);
        EXPECT_LE(m.setpoint_max_n, d.tension_max_n + 1e-9);
        EXPECT_GT(m.contact_share, 0.2) << m.contact_share;
        RecordProperty(std::string(name) + "_true_tension_max_n", std::to_string(m.true_tension_max_n));
        RecordProperty(std::string(name) + "_safety_trips", std::to_string(m.safety_trips));
    }
}

// A description that skipped validation (rotor inertia 1e-300 kg·m²) sends the simulated plant
// to non-finite numbers within a few ticks: the session stops with an error naming the device.
TEST(TensionMonitor, ANonFinitePlantStopsTheSession) {
    WireDeviceConfig d = default_device_config("three-wire");
    d.name = "broken drum";
    d.motor.rotor_inertia_kg_m2 = 1e-300;
    const ExplorationPath path = ExplorationPath::line(Vec2(40, 60), Vec2(120, 60));
    HapticSession session(d, path, HapticSessionOptions{});
    TraceRow row;
    try {
        for (int k = 0; k < 1000; ++k) session.tick(row);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("broken drum"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
}

TEST(TensionMonitor, HandSpeedBeyondItsLimitIsRefusedNamingTheParameter) {
    const PlaneSurface plane(10.0);
    const ExplorationPath path = ExplorationPath::line(Vec2(40, 60), Vec2(120, 60));
    ExploreOptions o;
    o.user.speed_mm_s = 10000.0;
    try {
        ExploreSession(default_device_config("three-wire"), plane, path, o);
        FAIL();
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.parameter(), "VirtualUserParams::speed_mm_s");
    }
}

}  // namespace
}  // namespace videt::haptics
