#pragma once
// The exploration trace as a picture (the paper's Fig. 7), SVG text written by our own code:
//  - top: an oblique 3D view of the relief (profiles along x, hidden lines removed by painting
//    from back to front) with the thimble's trace over it — red in contact, blue in free space;
//  - bottom: along time, the thimble's height z and the relief height under it (mm), the
//    ticks in contact shaded.
// The rows are those a haptic session kept for plots (HapticSession::history()).
#include <span>
#include <string>

#include "videt/haptics/contact/surface.hpp"
#include "videt/haptics/session/trace.hpp"

namespace videt::plot {

struct TracePlotOptions {
    std::string title;
    int width_px = 960;
    int max_points = 4000;   // the trace is thinned to at most this many points
    int profiles = 50;       // relief profiles drawn in the 3D view
};

std::string trace_plot_svg(std::span<const haptics::TraceRow> rows, const haptics::Surface& surface,
                           double extent_x_mm, double extent_y_mm, const TracePlotOptions& options = {});

}  // namespace videt::plot
