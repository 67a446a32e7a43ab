#pragma once
// Walking a segment over a piecewise-planar height field (private to the haptics library).
// The caller splits the segment at every place where the surface under it may change plane
// (grid lines, diagonals, profile knots) and tells, for each piece, the plane under it; the
// walk finds the first place where the segment goes below the surface — inside a piece (a
// face) or at a break where the height jumps up (a vertical wall). Exact for piecewise-planar
// surfaces: between two breaks both the segment and the surface are straight.
#include <cmath>

#include "videt/haptics/contact/surface.hpp"

namespace videt::haptics::detail {

// z = c + gx·x + gy·y over one piece.
struct LocalPlane {
    double c = 0.0, gx = 0.0, gy = 0.0;
    double at(double x, double y) const { return c + gx * x + gy * y; }
    Vec3 normal() const { return Vec3(-gx, -gy, 1.0).normalized(); }
};

// One break: where it is along the segment and, if the height jumps there, which way a wall
// would face (unit, horizontal, against the motion).
struct Break {
    double fraction = 1.0;
    Vec3 wall_normal = Vec3::UnitX();
};

// next_break(s) → Break with fraction > s (or 1 at the end); plane_at(s) → LocalPlane of the
// piece containing fraction s (called at the middle of each piece). start_height is the
// surface height at `from` as height_mm() reports it (the lower side of a wall standing
// exactly there); a segment starting on a wall's face and heading into it enters that wall,
// facing start_wall_normal.
template <class NextBreak, class PlaneAt>
bool walk_segment(const Vec3& from, const Vec3& to, double tolerance, NextBreak&& next_break, PlaneAt&& plane_at,
                  SurfaceEntry& out, double start_height, const Vec3& start_wall_normal) {
    const Vec3 delta = to - from;
    auto pos = [&](double s) { return Vec3(from + s * delta); };
    double s = 0.0;
    Break brk = next_break(0.0);
    LocalPlane plane = plane_at(0.5 * brk.fraction);
    double d_a = from.z() - plane.at(from.x(), from.y());
    if (d_a < -tolerance) {
        out.fraction = 0.0;
        out.point_mm = from;
        // On a wall's face (not below the surface there): the wall itself is entered.
        out.normal = from.z() >= start_height - tolerance ? start_wall_normal : plane.normal();
        return true;
    }
    bool first = true;
    Vec3 wall_normal = Vec3::UnitX();
    double previous_end_height = 0.0;
    // A piece count far beyond any real surface guards against a broken next_break.
    for (int guard = 0; guard < 1000000; ++guard) {
        if (!first) {
            brk = next_break(s);
            plane = plane_at(0.5 * (s + brk.fraction));
            const Vec3 p = pos(s);
            const double h = plane.at(p.x(), p.y());
            d_a = p.z() - h;
            if (d_a < -tolerance) {
                out.fraction = s;
                out.point_mm = p;
                // A rise in height at the break is a wall; otherwise it is rounding at a seam.
                out.normal = h - previous_end_height > tolerance ? wall_normal : plane.normal();
                return true;
            }
        }
        first = false;
        const double s_b = brk.fraction;
        const Vec3 q = pos(s_b);
        const double h_b = plane.at(q.x(), q.y());
        const double d_b = q.z() - h_b;
        if (d_b < -tolerance) {
            const double da = std::max(d_a, 0.0);
            const double sr = s + (s_b - s) * (da / (da - d_b));
            const Vec3 r = pos(sr);
            out.fraction = sr;
            out.point_mm = Vec3(r.x(), r.y(), plane.at(r.x(), r.y()));
            out.normal = plane.normal();
            return true;
        }
        if (s_b >= 1.0) return false;
        previous_end_height = h_b;
        wall_normal = brk.wall_normal;
        s = s_b;
    }
    return false;
}

}  // namespace videt::haptics::detail
