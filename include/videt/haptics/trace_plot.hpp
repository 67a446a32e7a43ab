#pragma once
// The exploration trace as a picture (the paper's Fig. 7), SVG text written by our own code:
//  - top: an oblique 3D view of the relief (profiles along x, hidden lines removed by painting
//    from back to front) with the thimble's trace over it — red in contact, blue in free space;
//  - bottom: along time, the thimble's height z and the relief height under it (mm), the
//    ticks in contact shaded.
#include <string>
#include <vector>

#include "videt/haptics/explore_session.hpp"
#include "videt/haptics/surface.hpp"

namespace videt::haptics {

struct TracePlotOptions {
    std::string title;
    int width_px = 960;
    int max_points = 4000;   // the trace is thinned to at most this many points
    int profiles = 50;       // relief profiles drawn in the 3D view
};

std::string trace_plot_svg(const std::vector<TraceSample>& samples, const Surface& surface, double extent_x_mm,
                           double extent_y_mm, const TracePlotOptions& options = {});

}  // namespace videt::haptics
