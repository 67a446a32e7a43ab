#pragma once
// ExploreSession: a simulated exploration of a surface — the virtual user's finger on a
// simulated wire device, the HapticController rendering the surface, on simulated time (as
// fast as the CPU allows) and deterministic for a seed. Per control tick it can write one
// trace row (CSV), and it gathers the metrics of paper §4 / DESIGN §5: how closely the
// thimble's trace follows the surface while in contact, time in contact, clipping, tensions.
//
// Trace columns (one row per tick; x, y, z: the thimble as the device measures it; surface_z:
// the relief height under it; f: the force the wires are told to make, Σ set-point ·
// direction; tension: the tension sensors; torque: the motor commands):
//   t_s,x_mm,y_mm,z_mm,proxy_x_mm,proxy_y_mm,proxy_z_mm,surface_z_mm,contact,
//   ideal_fx_n,ideal_fy_n,ideal_fz_n,fx_n,fy_n,fz_n,tension_1_n,…,tension_K_n,torque_1_nm,…,torque_K_nm
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "videt/haptics/exploration_path.hpp"
#include "videt/haptics/haptic_controller.hpp"
#include "videt/haptics/surface.hpp"
#include "videt/haptics/virtual_user.hpp"
#include "videt/haptics/wire_device_config.hpp"

namespace videt::haptics {

struct ExploreOptions {
    double seconds = 20.0;               // simulated time, including the user's initial hold
    std::uint64_t seed = 1;              // sensor noise
    RenderParams render;
    VirtualUserParams user;
    double start_height_above_mm = 10.0; // the finger starts this far above the highest surface point under the path
    int plot_every_ticks = 2;            // keep one sample in this many for plots
};

struct ExploreMetrics {
    int wire_count = 0;
    double tension_min_limit_n = 0.0, tension_max_limit_n = 0.0;
    long long ticks = 0;
    double simulated_s = 0.0;
    double wall_s = 0.0;
    double simulated_per_wall_s = 0.0;
    long long contact_ticks = 0;
    double contact_share = 0.0;
    // While in contact: z − surface_z, mm.
    double rms_z_error_mm = 0.0;
    double max_abs_z_error_mm = 0.0;
    double mean_z_error_mm = 0.0;
    // While in contact: Euclidean distance from the thimble to the nearest surface point, mm
    // (unlike z − surface_z it does not count a wall's height when the thimble presses a wall).
    double rms_distance_mm = 0.0;
    double max_distance_mm = 0.0;
    // Penetration: |proxy − thimble| in contact (the god-object's depth), and the deepest the
    // thimble went below the surface under it.
    double max_penetration_mm = 0.0;
    double max_below_surface_mm = 0.0;
    double clipped_share = 0.0;             // of all ticks
    double clipped_share_in_contact = 0.0;  // of contact ticks
    double idle_share = 0.0;                // ticks at minimum tension only
    // Tensions: the sensors (measured), the simulated cables (true), the set-points.
    double measured_tension_min_n = 0.0, measured_tension_max_n = 0.0;
    double true_tension_min_n = 0.0, true_tension_max_n = 0.0;
    double setpoint_min_n = 0.0, setpoint_max_n = 0.0;
    double torque_max_abs_nm = 0.0;
    // Position estimate versus the simulated truth.
    double position_error_rms_mm = 0.0, position_error_max_mm = 0.0;
    double max_force_n = 0.0;  // largest |applied force|
    long long reflex_lifts = 0;  // the virtual user's wall-reflex lifts (VirtualUser::bumps)
};

// One kept sample for plots (the thimble as measured, the proxy and the surface under it).
struct TraceSample {
    float t_s, x_mm, y_mm, z_mm, proxy_z_mm, surface_z_mm;
    bool contact;
};

class ExploreSession {
public:
    ExploreSession(const WireDeviceConfig& device, const Surface& surface, const ExplorationPath& path,
                   const ExploreOptions& options);

    // Runs the whole exploration. When `trace` is not null, writes the header and one row per
    // tick to it. Returns the metrics.
    ExploreMetrics run(std::FILE* trace);

    const std::vector<TraceSample>& samples() const { return samples_; }
    const WireDeviceConfig& device() const { return device_; }

private:
    WireDeviceConfig device_;
    const Surface& surface_;
    const ExplorationPath& path_;
    ExploreOptions options_;
    std::vector<TraceSample> samples_;
};

// The trace's header line (without newline) for a device with `wires` wires.
std::string trace_header(int wires);

// Metrics as a JSON object text (keys as the struct's fields).
std::string to_json(const ExploreMetrics& metrics, int indent = 2);

}  // namespace videt::haptics
