// Simulated exploration: a haptic session ticked in simulated time, its trace and metrics.
#include "videt/haptics/session/explore_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "videt/error.hpp"

namespace videt::haptics {
namespace {

double highest_along(const Surface& surface, const ExplorationPath& path) {
    if (surface.empty()) return 0.0;
    double top = -std::numeric_limits<double>::infinity();
    // Every 0.5 mm, in one walk along the path; past 2^20 samples (524 m) spread out, with the
    // path's own points too, so that a long path costs what its points do.
    path.for_each_sample(0.5, std::int64_t{1} << 20,
                         [&](const Vec2& p) { top = std::max(top, surface.height_mm(p.x(), p.y())); });
    return std::isfinite(top) ? top : 0.0;
}

}  // namespace

void ExploreOptions::validate() const {
    if (!(seconds > 0.0) || !std::isfinite(seconds) || seconds > kMaxSessionSeconds)
        throw ParameterError("ExploreOptions::seconds",
                             "must be in (0, " + std::to_string(static_cast<long>(kMaxSessionSeconds)) + "] s");
    user.validate();
}

ExploreSession::ExploreSession(const WireDeviceConfig& device, const Surface& surface, const ExplorationPath& path,
                               const ExploreOptions& options)
    : device_(device), surface_(surface), path_(path), options_(options) {
    options.validate();
}

ExploreSession::~ExploreSession() = default;

std::span<const TraceRow> ExploreSession::history() const {
    return session_ ? session_->history().rows() : std::span<const TraceRow>();
}

ExploreMetrics ExploreSession::run(std::FILE* trace) {
    const double period = device_.control_period_s();
    const long long ticks = std::llround(options_.seconds / period);
    HapticSessionOptions so;
    so.render = options_.render;
    so.user = options_.user;
    so.seed = options_.seed;
    so.start_z_mm = highest_along(surface_, path_) + options_.start_height_above_mm;
    so.surface = &surface_;
    so.planned_ticks = ticks;
    so.plot_every_ticks = options_.plot_every_ticks;
    session_.reset();
    session_ = std::make_unique<HapticSession>(device_, path_, so);
    std::optional<TraceCsvWriter> writer;
    if (trace) writer.emplace(trace, device_.wire_count);

    TraceRow row;
    const auto wall_start = std::chrono::steady_clock::now();
    long long k = 0;
    for (; k < ticks; ++k) {
        if (options_.stop && options_.stop->load(std::memory_order_relaxed)) break;
        session_->tick(row);
        if (writer) writer->write(row);
    }
    const auto wall_end = std::chrono::steady_clock::now();
    ExploreMetrics m;
    static_cast<SessionStatistics&>(m) = session_->statistics();
    m.interrupted = k < ticks;
    m.simulated_s = static_cast<double>(k) * period;
    m.wall_s = std::chrono::duration<double>(wall_end - wall_start).count();
    m.simulated_per_wall_s = m.wall_s > 0.0 ? m.simulated_s / m.wall_s : 0.0;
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
        {"max_force_rate_n_per_s", m.max_force_rate_n_per_s},
        {"max_commanded_force_n", m.max_commanded_force_n},
        {"reflex_lifts", m.reflex_lifts},
        {"safety_trips", m.safety_trips},
        {"safety_hold_ticks", m.safety_hold_ticks},
    };
    return j.dump(indent);
}

}  // namespace videt::haptics
