// Simulated exploration: virtual user + simulated device + haptic controller, metrics, trace.
#include "videt/haptics/explore_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "videt/error.hpp"
#include "videt/haptics/simulated_wire_device.hpp"

namespace videt::haptics {
namespace {

double highest_along(const Surface& surface, const ExplorationPath& path) {
    double top = surface.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
    if (surface.empty()) return top;
    const double len = path.length_mm();
    const int n = std::max(2, static_cast<int>(len / 0.5) + 1);
    for (int k = 0; k < n; ++k) {
        const Vec2 p = path.at(len * k / (n - 1));
        top = std::max(top, surface.height_mm(p.x(), p.y()));
    }
    return std::isfinite(top) ? top : 0.0;
}

// Appends "%.6g"-style numbers to a fixed buffer; the trace row never allocates.
struct RowBuffer {
    char text[1024];
    int used = 0;
    void add(double v) {
        if (used > 0 && used < static_cast<int>(sizeof text)) text[used++] = ',';
        const int w = std::snprintf(text + used, sizeof text - used, "%.6g", v);
        if (w > 0) used = std::min(used + w, static_cast<int>(sizeof text) - 1);
    }
    void add_int(int v) {
        if (used > 0 && used < static_cast<int>(sizeof text)) text[used++] = ',';
        const int w = std::snprintf(text + used, sizeof text - used, "%d", v);
        if (w > 0) used = std::min(used + w, static_cast<int>(sizeof text) - 1);
    }
};

}  // namespace

std::string trace_header(int wires) {
    std::string h =
        "t_s,x_mm,y_mm,z_mm,proxy_x_mm,proxy_y_mm,proxy_z_mm,surface_z_mm,contact,"
        "ideal_fx_n,ideal_fy_n,ideal_fz_n,fx_n,fy_n,fz_n";
    for (int k = 1; k <= wires; ++k) h += ",tension_" + std::to_string(k) + "_n";
    for (int k = 1; k <= wires; ++k) h += ",torque_" + std::to_string(k) + "_nm";
    return h;
}

ExploreSession::ExploreSession(const WireDeviceConfig& device, const Surface& surface, const ExplorationPath& path,
                               const ExploreOptions& options)
    : device_(device), surface_(surface), path_(path), options_(options) {
    if (!(options.seconds > 0.0) || !std::isfinite(options.seconds) || options.seconds > 3600.0)
        throw Error("--seconds: must be in (0, 3600]");
}

ExploreMetrics ExploreSession::run(std::FILE* trace) {
    const WireDeviceConfig& d = device_;
    const int n = d.wire_count;
    const double period = d.control_period_s();
    const int substeps = d.physics_substeps();
    const double dt = period / substeps;
    const long long ticks = static_cast<long long>(std::llround(options_.seconds / period));

    VirtualUser user(options_.user, path_);
    const double start_z = highest_along(surface_, path_) + options_.start_height_above_mm;
    user.reset(start_z);
    SimulatedWireDevice device(d, options_.seed);
    device.reset(user.position_mm(), d.tension_min_n);
    user.reset(start_z, device.cable_force_n());
    HapticController controller(d, options_.render);
    controller.set_surface(&surface_);
    controller.reset(user.position_mm());

    const int keep_every = std::max(1, options_.plot_every_ticks);
    samples_.clear();
    samples_.reserve(static_cast<std::size_t>(ticks / keep_every + 1));
    if (trace) {
        const std::string header = trace_header(n);
        std::fprintf(trace, "%s\n", header.c_str());
    }

    ExploreMetrics m;
    m.wire_count = n;
    m.tension_min_limit_n = d.tension_min_n;
    m.tension_max_limit_n = d.tension_max_n;
    const double inf = std::numeric_limits<double>::infinity();
    m.measured_tension_min_n = m.true_tension_min_n = m.setpoint_min_n = inf;
    m.measured_tension_max_n = m.true_tension_max_n = m.setpoint_max_n = -inf;
    double sum_sq = 0.0, sum = 0.0, pos_sq = 0.0, dist_sq = 0.0;
    long long clipped = 0, clipped_contact = 0, idle = 0;

    HapticTick tick;
    const auto wall_start = std::chrono::steady_clock::now();
    for (long long k = 0; k < ticks; ++k) {
        const Vec3 truth = device.true_thimble_mm();
        controller.tick(device, tick);
        const Vec3& x = tick.thimble_mm;
        const double surface_z = surface_.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                  : surface_.height_mm(x.x(), x.y());
        // Metrics.
        if (tick.contact) {
            ++m.contact_ticks;
            const double e = x.z() - surface_z;
            sum += e;
            sum_sq += e * e;
            m.max_abs_z_error_mm = std::max(m.max_abs_z_error_mm, std::abs(e));
            const double depth = (tick.proxy_mm - x).norm();
            m.max_penetration_mm = std::max(m.max_penetration_mm, depth);
            // The proxy lies on the surface, so the nearest point is no farther than it.
            double dist = surface_.distance_mm(x, depth + 0.05);
            if (!std::isfinite(dist)) dist = depth;
            dist_sq += dist * dist;
            m.max_distance_mm = std::max(m.max_distance_mm, dist);
            if (tick.clipped) ++clipped_contact;
        }
        if (std::isfinite(surface_z)) m.max_below_surface_mm = std::max(m.max_below_surface_mm, surface_z - x.z());
        if (tick.clipped) ++clipped;
        if (tick.idle) ++idle;
        for (int w = 0; w < n; ++w) {
            m.measured_tension_min_n = std::min(m.measured_tension_min_n, tick.measured_tension_n[w]);
            m.measured_tension_max_n = std::max(m.measured_tension_max_n, tick.measured_tension_n[w]);
            m.setpoint_min_n = std::min(m.setpoint_min_n, tick.setpoint_n[w]);
            m.setpoint_max_n = std::max(m.setpoint_max_n, tick.setpoint_n[w]);
            m.torque_max_abs_nm = std::max(m.torque_max_abs_nm, std::abs(tick.torque_nm[w]));
        }
        m.max_force_n = std::max(m.max_force_n, tick.applied_force_n.norm());
        const double pe = (truth - x).norm();
        pos_sq += pe * pe;
        m.position_error_max_mm = std::max(m.position_error_max_mm, pe);
        if (k % keep_every == 0)
            samples_.push_back(TraceSample{static_cast<float>(tick.time_s), static_cast<float>(x.x()),
                                           static_cast<float>(x.y()), static_cast<float>(x.z()),
                                           static_cast<float>(tick.proxy_mm.z()), static_cast<float>(surface_z),
                                           tick.contact});
        if (trace) {
            RowBuffer row;
            row.add(tick.time_s);
            for (int a = 0; a < 3; ++a) row.add(x[a]);
            for (int a = 0; a < 3; ++a) row.add(tick.proxy_mm[a]);
            row.add(surface_z);
            row.add_int(tick.contact ? 1 : 0);
            for (int a = 0; a < 3; ++a) row.add(tick.ideal_force_n[a]);
            for (int a = 0; a < 3; ++a) row.add(tick.applied_force_n[a]);
            for (int w = 0; w < n; ++w) row.add(tick.measured_tension_n[w]);
            for (int w = 0; w < n; ++w) row.add(tick.torque_nm[w]);
            row.text[row.used++] = '\n';
            std::fwrite(row.text, 1, static_cast<std::size_t>(row.used), trace);
        }
        // Physics until the next tick: cables and finger, torques held.
        for (int s = 0; s < substeps; ++s) {
            const Vec3 f = device.step(dt, user.position_mm(), user.velocity_mm_s());
            user.step(dt, f);
            for (int w = 0; w < n; ++w) {
                const double t = device.true_tension_n(w);
                m.true_tension_min_n = std::min(m.true_tension_min_n, t);
                m.true_tension_max_n = std::max(m.true_tension_max_n, t);
            }
        }
    }
    const auto wall_end = std::chrono::steady_clock::now();
    m.ticks = ticks;
    m.reflex_lifts = user.bumps();
    m.simulated_s = ticks * period;
    m.wall_s = std::chrono::duration<double>(wall_end - wall_start).count();
    m.simulated_per_wall_s = m.wall_s > 0.0 ? m.simulated_s / m.wall_s : 0.0;
    if (ticks > 0) {
        m.contact_share = static_cast<double>(m.contact_ticks) / ticks;
        m.clipped_share = static_cast<double>(clipped) / ticks;
        m.idle_share = static_cast<double>(idle) / ticks;
        m.position_error_rms_mm = std::sqrt(pos_sq / ticks);
    }
    if (m.contact_ticks > 0) {
        m.rms_z_error_mm = std::sqrt(sum_sq / m.contact_ticks);
        m.mean_z_error_mm = sum / m.contact_ticks;
        m.rms_distance_mm = std::sqrt(dist_sq / m.contact_ticks);
        m.clipped_share_in_contact = static_cast<double>(clipped_contact) / m.contact_ticks;
    }
    return m;
}

std::string to_json(const ExploreMetrics& m, int indent) {
    nlohmann::json j = {
        {"wires", m.wire_count},
        {"tension_limits_n", {m.tension_min_limit_n, m.tension_max_limit_n}},
        {"ticks", m.ticks},
        {"simulated_s", m.simulated_s},
        {"wall_s", m.wall_s},
        {"simulated_s_per_wall_s", m.simulated_per_wall_s},
        {"contact_share", m.contact_share},
        {"rms_z_minus_surface_in_contact_mm", m.rms_z_error_mm},
        {"max_abs_z_minus_surface_in_contact_mm", m.max_abs_z_error_mm},
        {"mean_z_minus_surface_in_contact_mm", m.mean_z_error_mm},
        {"rms_distance_to_surface_in_contact_mm", m.rms_distance_mm},
        {"max_distance_to_surface_in_contact_mm", m.max_distance_mm},
        {"max_penetration_mm", m.max_penetration_mm},
        {"max_below_surface_mm", m.max_below_surface_mm},
        {"clipped_share", m.clipped_share},
        {"clipped_share_in_contact", m.clipped_share_in_contact},
        {"idle_share", m.idle_share},
        {"tension_min_n", m.measured_tension_min_n},
        {"tension_max_n", m.measured_tension_max_n},
        {"true_tension_min_n", m.true_tension_min_n},
        {"true_tension_max_n", m.true_tension_max_n},
        {"setpoint_min_n", m.setpoint_min_n},
        {"setpoint_max_n", m.setpoint_max_n},
        {"torque_max_abs_nm", m.torque_max_abs_nm},
        {"position_error_rms_mm", m.position_error_rms_mm},
        {"position_error_max_mm", m.position_error_max_mm},
        {"max_force_n", m.max_force_n},
        {"reflex_lifts", m.reflex_lifts},
    };
    return j.dump(indent);
}

}  // namespace videt::haptics
