// Analytic surfaces: a tilted plane and a profile in x with vertical walls.
#include "videt/haptics/contact/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "haptics/contact/segment_walk.hpp"
#include "videt/error.hpp"

namespace videt::haptics {

PlaneSurface::PlaneSurface(double height_at_origin_mm, double slope_x, double slope_y)
    : h0_(height_at_origin_mm), sx_(slope_x), sy_(slope_y), normal_(Vec3(-slope_x, -slope_y, 1.0).normalized()) {}

double PlaneSurface::height_mm(double x_mm, double y_mm) const { return h0_ + sx_ * x_mm + sy_ * y_mm; }

Vec3 PlaneSurface::normal(double, double) const { return normal_; }

bool PlaneSurface::first_entry(const Vec3& from, const Vec3& to, double tolerance, SurfaceEntry& out) const {
    if (!from.allFinite() || !to.allFinite()) return false;
    const detail::LocalPlane plane{h0_, sx_, sy_};
    return detail::walk_segment(
        from, to, tolerance, [](double) { return detail::Break{}; }, [&](double) { return plane; }, out,
        height_mm(from.x(), from.y()), Vec3::UnitX());
}

double PlaneSurface::distance_mm(const Vec3& p, double radius_mm) const {
    const double d = std::abs((p.z() - height_mm(p.x(), p.y())) * normal_.z());
    return d <= radius_mm ? d : std::numeric_limits<double>::infinity();
}

ProfileSurface::ProfileSurface(double x_start_mm, std::vector<Piece> pieces) : x_start_(x_start_mm), pieces_(std::move(pieces)) {
    if (pieces_.empty()) throw Error("ProfileSurface: no pieces");
    double x = x_start_;
    if (!std::isfinite(x)) throw Error("ProfileSurface: start not finite");
    for (const Piece& p : pieces_) {
        if (!std::isfinite(p.x_end_mm) || !std::isfinite(p.begin_mm) || !std::isfinite(p.end_mm) || !(p.x_end_mm > x))
            throw Error("ProfileSurface: pieces must be finite and increasing in x");
        x = p.x_end_mm;
    }
}

ProfileSurface ProfileSurface::ridge(double x_centre_mm, double width_mm, double height_mm, double base_mm) {
    const double a = x_centre_mm - 0.5 * width_mm, b = x_centre_mm + 0.5 * width_mm;
    const double top = base_mm + height_mm;
    return ProfileSurface(a - 1.0, {{a, base_mm, base_mm}, {b, top, top}, {b + 1.0, base_mm, base_mm}});
}

ProfileSurface ProfileSurface::step(double x_step_mm, double low_mm, double high_mm) {
    return ProfileSurface(x_step_mm - 1.0, {{x_step_mm, low_mm, low_mm}, {x_step_mm + 1.0, high_mm, high_mm}});
}

ProfileSurface ProfileSurface::wedge(double x_centre_mm, double half_width_mm, double height_mm, double base_mm) {
    const double top = base_mm + height_mm;
    return ProfileSurface(x_centre_mm - half_width_mm,
                          {{x_centre_mm, base_mm, top}, {x_centre_mm + half_width_mm, top, base_mm}});
}

int ProfileSurface::piece_at(double x_mm) const {
    // Pieces are few (test surfaces): a linear scan.
    const int n = static_cast<int>(pieces_.size());
    for (int k = 0; k < n; ++k)
        if (x_mm < pieces_[k].x_end_mm) return k;
    return n - 1;
}

double ProfileSurface::piece_height(int k, double x_mm) const {
    const double x0 = k == 0 ? x_start_ : pieces_[k - 1].x_end_mm;
    const Piece& p = pieces_[k];
    const double t = std::clamp((x_mm - x0) / (p.x_end_mm - x0), 0.0, 1.0);
    return p.begin_mm + t * (p.end_mm - p.begin_mm);
}

double ProfileSurface::piece_slope(int k) const {
    const double x0 = k == 0 ? x_start_ : pieces_[k - 1].x_end_mm;
    return (pieces_[k].end_mm - pieces_[k].begin_mm) / (pieces_[k].x_end_mm - x0);
}

double ProfileSurface::height_mm(double x_mm, double) const {
    // Exactly on a wall: the lower of its two sides (a point on the wall's face is on the surface).
    const int n = static_cast<int>(pieces_.size());
    for (int k = 0; k + 1 < n; ++k)
        if (x_mm == pieces_[k].x_end_mm) return std::min(pieces_[k].end_mm, pieces_[k + 1].begin_mm);
    return piece_height(piece_at(x_mm), x_mm);
}

Vec3 ProfileSurface::normal(double x_mm, double) const {
    const int k = piece_at(x_mm);
    const double x0 = k == 0 ? x_start_ : pieces_[k - 1].x_end_mm;
    const bool inside = x_mm >= x0 && x_mm <= pieces_[k].x_end_mm;
    return Vec3(inside ? -piece_slope(k) : 0.0, 0.0, 1.0).normalized();
}

double ProfileSurface::distance_mm(const Vec3& p, double radius_mm) const {
    // The profile as a polyline in (x, z), walls included, extended flat past both ends.
    auto segment = [&](double ax, double az, double bx, double bz) {
        const double dx = bx - ax, dz = bz - az, len2 = dx * dx + dz * dz;
        const double t = len2 > 0.0 ? std::clamp(((p.x() - ax) * dx + (p.z() - az) * dz) / len2, 0.0, 1.0) : 0.0;
        return std::hypot(p.x() - (ax + t * dx), p.z() - (az + t * dz));
    };
    const double far = 1e9;
    double best = segment(x_start_ - far, pieces_.front().begin_mm, x_start_, pieces_.front().begin_mm);
    double x0 = x_start_;
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
        const Piece& q = pieces_[k];
        if (k > 0) best = std::min(best, segment(x0, pieces_[k - 1].end_mm, x0, q.begin_mm));  // wall
        best = std::min(best, segment(x0, q.begin_mm, q.x_end_mm, q.end_mm));
        x0 = q.x_end_mm;
    }
    best = std::min(best, segment(x0, pieces_.back().end_mm, x0 + far, pieces_.back().end_mm));
    return best <= radius_mm ? best : std::numeric_limits<double>::infinity();
}

bool ProfileSurface::first_entry(const Vec3& from, const Vec3& to, double tolerance, SurfaceEntry& out) const {
    if (!from.allFinite() || !to.allFinite()) return false;
    const double dx = to.x() - from.x();
    const int n = static_cast<int>(pieces_.size());
    // Breaks: the knots (x_start and every x_end) the segment crosses, in order along it.
    auto next_break = [&](double s) {
        detail::Break b;
        b.fraction = 1.0;
        b.wall_normal = Vec3(dx > 0.0 ? -1.0 : 1.0, 0.0, 0.0);
        if (dx == 0.0) return b;
        const double x_now = from.x() + s * dx;
        for (int k = -1; k < n; ++k) {
            const double knot = k < 0 ? x_start_ : pieces_[k].x_end_mm;
            if ((dx > 0.0 && knot > x_now) || (dx < 0.0 && knot < x_now)) {
                const double f = (knot - from.x()) / dx;
                if (f > s && f < b.fraction) b.fraction = f;
            }
        }
        return b;
    };
    auto plane_at = [&](double s) {
        const double x = from.x() + s * dx;
        int k = piece_at(x);
        // A segment standing exactly on a wall (no motion across it) is on the wall's lower side.
        if (dx == 0.0 && k > 0 && x == pieces_[k - 1].x_end_mm && pieces_[k - 1].end_mm < pieces_[k].begin_mm) --k;
        const double x0 = k == 0 ? x_start_ : pieces_[k - 1].x_end_mm;
        detail::LocalPlane plane;
        if (x < x0) {
            plane.c = pieces_[k].begin_mm;  // before the first knot: constant
        } else if (x > pieces_[k].x_end_mm) {
            plane.c = pieces_[k].end_mm;  // after the last knot: constant
        } else {
            plane.gx = piece_slope(k);
            plane.c = pieces_[k].begin_mm - plane.gx * x0;
        }
        return plane;
    };
    return detail::walk_segment(from, to, tolerance, next_break, plane_at, out, height_mm(from.x(), from.y()),
                                Vec3(dx > 0.0 ? -1.0 : 1.0, 0.0, 0.0));
}

}  // namespace videt::haptics
