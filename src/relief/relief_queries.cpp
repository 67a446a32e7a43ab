// The haptic side's queries on a built relief model. Each one touches only the grid cells
// near the query (found by index arithmetic), prunes them by their bounding boxes, and tests
// the few triangles left exactly.
#include <algorithm>
#include <cmath>
#include <limits>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {
namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, §5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// Segment from + t·dir, t ∈ [0, 1], against triangle abc (Möller–Trumbore); both sides count,
// edges included. Returns t or a negative value.
double segment_triangle(const Vec3& from, const Vec3& dir, const Vec3& a, const Vec3& b, const Vec3& c) {
    constexpr double kEdge = 1e-12;
    const Vec3 e1 = b - a, e2 = c - a;
    const Vec3 q = dir.cross(e2);
    const double det = e1.dot(q);
    if (std::abs(det) < 1e-300) return -1.0;
    const double inv = 1.0 / det;
    const Vec3 s = from - a;
    const double u = s.dot(q) * inv;
    if (u < -kEdge || u > 1.0 + kEdge) return -1.0;
    const Vec3 r = s.cross(e1);
    const double v = dir.dot(r) * inv;
    if (v < -kEdge || u + v > 1.0 + kEdge) return -1.0;
    const double t = e2.dot(r) * inv;
    return (t >= 0.0 && t <= 1.0) ? t : -1.0;
}

double sq(double v) { return v * v; }

// The four corner heights of a cell (h points at its top-left vertex) and their range.
struct CellHeights {
    double tl, tr, bl, br, lo, hi;
    bool valid;
    CellHeights(const float* h, int columns)
        : tl(h[0]), tr(h[1]), bl(h[columns]), br(h[columns + 1]),
          lo(std::min(std::min(tl, tr), std::min(bl, br))), hi(std::max(std::max(tl, tr), std::max(bl, br))),
          valid(!std::isnan(tl + tr + bl + br)) {}
};

}  // namespace

void ReliefModel::locate(double x_mm, double y_mm, int& ci, int& cj, double& fx, double& fy) const {
    const double gx = x_mm / spacing_mm_;
    const double gy = (rows_ - 1) - y_mm / spacing_mm_;  // grid rows count downward
    ci = std::clamp(static_cast<int>(std::floor(gx)), 0, cells_x() - 1);
    cj = std::clamp(static_cast<int>(std::floor(gy)), 0, cells_y() - 1);
    fx = gx - ci;
    fy = gy - cj;
}

std::optional<double> ReliefModel::height_at(double x_mm, double y_mm) const {
    if (empty() || !(x_mm >= 0.0 && x_mm <= extent_x_mm() && y_mm >= 0.0 && y_mm <= extent_y_mm()))
        return std::nullopt;
    int ci, cj;
    double fx, fy;
    locate(x_mm, y_mm, ci, cj, fx, fy);
    const float* h = height_mm_.data() + index(ci, cj);
    const double htl = h[0], htr = h[1], hbl = h[columns_], hbr = h[columns_ + 1];
    if (std::isnan(htl + htr + hbl + hbr)) return std::nullopt;  // a dropped cell
    if (fx >= fy) return htl + fx * (htr - htl) + fy * (hbr - htr);  // upper right (TL, BR, TR)
    return htl + fy * (hbl - htl) + fx * (hbr - hbl);                // lower left (TL, BL, BR)
}

std::optional<HeightSample> ReliefModel::sample_at(double x_mm, double y_mm) const {
    if (empty() || !(x_mm >= 0.0 && x_mm <= extent_x_mm() && y_mm >= 0.0 && y_mm <= extent_y_mm()))
        return std::nullopt;
    int ci, cj;
    double fx, fy;
    locate(x_mm, y_mm, ci, cj, fx, fy);
    const std::size_t c = cell_index(ci, cj);
    const float* h = height_mm_.data() + index(ci, cj);
    const double htl = h[0], htr = h[1], hbl = h[columns_], hbr = h[columns_ + 1];
    if (std::isnan(htl + htr + hbl + hbr)) return std::nullopt;  // a dropped cell
    HeightSample out;
    if (fx >= fy) {
        out.height_mm = htl + fx * (htr - htl) + fy * (hbr - htr);
        out.normal = Vec3(htl - htr, hbr - htr, spacing_mm_).normalized();
        out.smooth_normal = ((1.0 - fx) * vertex_normal(ci, cj) + (fx - fy) * vertex_normal(ci + 1, cj) + fy * vertex_normal(ci + 1, cj + 1)).normalized();
        out.triangle = static_cast<int>(2 * c);
    } else {
        out.height_mm = htl + fy * (hbl - htl) + fx * (hbr - hbl);
        out.normal = Vec3(hbl - hbr, hbl - htl, spacing_mm_).normalized();
        out.smooth_normal = ((1.0 - fy) * vertex_normal(ci, cj) + (fy - fx) * vertex_normal(ci, cj + 1) + fx * vertex_normal(ci + 1, cj + 1)).normalized();
        out.triangle = static_cast<int>(2 * c + 1);
    }
    return out;
}

std::optional<SurfacePoint> ReliefModel::closest_point(const Vec3& p, double radius_mm) const {
    if (empty() || !(radius_mm >= 0.0) || !p.allFinite()) return std::nullopt;
    const double s = spacing_mm_;
    const double gx = p.x() / s, gy = (rows_ - 1) - p.y() / s, gr = radius_mm / s;
    // Cells whose footprint meets the square of side 2r around p.
    const int i_lo = std::max(0, static_cast<int>(std::floor(gx - gr)));
    const int i_hi = std::min(cells_x() - 1, static_cast<int>(std::floor(gx + gr)));
    const int j_lo = std::max(0, static_cast<int>(std::floor(gy - gr)));
    const int j_hi = std::min(cells_y() - 1, static_cast<int>(std::floor(gy + gr)));
    if (i_lo > i_hi || j_lo > j_hi) return std::nullopt;
    int ci, cj;
    double fx, fy;
    locate(p.x(), p.y(), ci, cj, fx, fy);
    ci = std::clamp(ci, i_lo, i_hi);
    cj = std::clamp(cj, j_lo, j_hi);

    double best2 = sq(radius_mm);
    int best_t = -1;
    Vec3 best_point = Vec3::Zero();
    const double top_y = (rows_ - 1) * s;
    auto visit = [&](int i, int j) {
        const double x0 = i * s, x1 = x0 + s, y1 = top_y - j * s, y0 = y1 - s;
        const double xy2 = sq(std::max({x0 - p.x(), 0.0, p.x() - x1})) + sq(std::max({y0 - p.y(), 0.0, p.y() - y1}));
        if (xy2 > best2) return;  // too far in plan: no need to read its heights
        const std::size_t c = cell_index(i, j);
        const CellHeights h(height_mm_.data() + index(i, j), columns_);
        if (!h.valid) return;
        if (xy2 + sq(std::max({h.lo - p.z(), 0.0, p.z() - h.hi})) > best2) return;
        const Vec3 tl(x0, y1, h.tl), tr(x1, y1, h.tr), bl(x0, y0, h.bl), br(x1, y0, h.br);
        // Each triangle is at least as far as its plane (normal n through tl): skip it if that
        // is already farther than the best; n·(p − tl) and |n|² need no square root.
        const double px = p.x() - x0, py = p.y() - y1, pz = p.z() - h.tl;
        const double ur_x = h.tl - h.tr, ur_y = h.br - h.tr, ll_x = h.bl - h.br, ll_y = h.bl - h.tl;
        const double ur_dot = ur_x * px + ur_y * py + s * pz, ll_dot = ll_x * px + ll_y * py + s * pz;
        if (sq(ur_dot) <= best2 * (sq(ur_x) + sq(ur_y) + s * s)) {
            const Vec3 q0 = closest_on_triangle(p, tl, br, tr);
            const double d0 = (q0 - p).squaredNorm();
            if (d0 <= best2) best2 = d0, best_t = static_cast<int>(2 * c), best_point = q0;
        }
        if (sq(ll_dot) <= best2 * (sq(ll_x) + sq(ll_y) + s * s)) {
            const Vec3 q1 = closest_on_triangle(p, tl, bl, br);
            const double d1 = (q1 - p).squaredNorm();
            if (d1 < best2 || (d1 == best2 && best_t < 0))
                best2 = d1, best_t = static_cast<int>(2 * c + 1), best_point = q1;
        }
    };
    // Rings of cells around p's cell, nearest first. Ring k is at least (k − 1 + m)·s away in
    // plan, m = p's distance to the nearest side of its cell in cell units (0 if p is off it).
    const double fx_in = gx - ci, fy_in = gy - cj;
    const double m = (fx_in >= 0 && fx_in <= 1 && fy_in >= 0 && fy_in <= 1)
                         ? std::min({fx_in, 1.0 - fx_in, fy_in, 1.0 - fy_in})
                         : 0.0;
    const int k_max = std::max({ci - i_lo, i_hi - ci, cj - j_lo, j_hi - cj});
    for (int k = 0; k <= k_max; ++k) {
        if (k >= 1 && sq((k - 1 + m) * s) > best2) break;
        if (k == 0) {
            visit(ci, cj);
            continue;
        }
        const int a = std::max(i_lo, ci - k), b = std::min(i_hi, ci + k);
        if (cj - k >= j_lo)
            for (int i = a; i <= b; ++i) visit(i, cj - k);
        if (cj + k <= j_hi)
            for (int i = a; i <= b; ++i) visit(i, cj + k);
        const int c0 = std::max(j_lo, cj - k + 1), c1 = std::min(j_hi, cj + k - 1);
        if (ci - k >= i_lo)
            for (int j = c0; j <= c1; ++j) visit(ci - k, j);
        if (ci + k <= i_hi)
            for (int j = c0; j <= c1; ++j) visit(ci + k, j);
    }
    if (best_t < 0) return std::nullopt;
    SurfacePoint out;
    out.point_mm = best_point;
    out.triangle = best_t;
    out.distance_mm = std::sqrt(best2);
    const Triangle tri = triangle(best_t);
    out.normal = tri.normal;
    return out;
}

int ReliefModel::triangles_within(const Vec3& p, double radius_mm, std::vector<int>& out) const {
    if (empty() || !(radius_mm >= 0.0) || !p.allFinite()) return 0;
    const double s = spacing_mm_;
    const double gx = p.x() / s, gy = (rows_ - 1) - p.y() / s, gr = radius_mm / s;
    const int i_lo = std::max(0, static_cast<int>(std::floor(gx - gr)));
    const int i_hi = std::min(cells_x() - 1, static_cast<int>(std::floor(gx + gr)));
    const int j_lo = std::max(0, static_cast<int>(std::floor(gy - gr)));
    const int j_hi = std::min(cells_y() - 1, static_cast<int>(std::floor(gy + gr)));
    const double r2 = sq(radius_mm);
    const double top_y = (rows_ - 1) * s;
    const std::size_t before = out.size();
    for (int j = j_lo; j <= j_hi; ++j) {
        const double y1 = top_y - j * s, y0 = y1 - s;
        const double near_y2 = sq(std::max({y0 - p.y(), 0.0, p.y() - y1}));
        if (near_y2 > r2) continue;
        const double dy0 = sq(p.y() - y0), dy1 = sq(p.y() - y1);
        for (int i = i_lo; i <= i_hi; ++i) {
            const double x0 = i * s, x1 = x0 + s;
            const double near_xy2 = sq(std::max({x0 - p.x(), 0.0, p.x() - x1})) + near_y2;
            if (near_xy2 > r2) continue;
            const CellHeights h(height_mm_.data() + index(i, j), columns_);
            if (!h.valid) continue;
            if (near_xy2 + sq(std::max({h.lo - p.z(), 0.0, p.z() - h.hi})) > r2) continue;
            // A triangle with a vertex inside the sphere is within it; one with every vertex
            // outside may still cross it: test those exactly.
            const double dx0 = sq(p.x() - x0), dx1 = sq(p.x() - x1);
            const double d_tl = dx0 + dy1 + sq(p.z() - h.tl), d_tr = dx1 + dy1 + sq(p.z() - h.tr);
            const double d_bl = dx0 + dy0 + sq(p.z() - h.bl), d_br = dx1 + dy0 + sq(p.z() - h.br);
            const int t0 = static_cast<int>(2 * cell_index(i, j));
            const bool shared_in = std::min(d_tl, d_br) <= r2;  // the diagonal's ends
            if (shared_in || d_tr <= r2 ||
                (closest_on_triangle(p, Vec3(x0, y1, h.tl), Vec3(x1, y0, h.br), Vec3(x1, y1, h.tr)) - p).squaredNorm() <= r2)
                out.push_back(t0);
            if (shared_in || d_bl <= r2 ||
                (closest_on_triangle(p, Vec3(x0, y1, h.tl), Vec3(x0, y0, h.bl), Vec3(x1, y0, h.br)) - p).squaredNorm() <= r2)
                out.push_back(t0 + 1);
        }
    }
    return static_cast<int>(out.size() - before);
}

std::optional<SurfacePoint> ReliefModel::first_hit(const Vec3& from, const Vec3& to) const {
    if (empty() || !from.allFinite() || !to.allFinite()) return std::nullopt;
    const double s = spacing_mm_;
    const Vec3 dir = to - from;
    // Grid coordinates (cells are unit squares, rows downward) along the segment.
    const double gx0 = from.x() / s, gy0 = (rows_ - 1) - from.y() / s;
    const double dgx = dir.x() / s, dgy = -dir.y() / s;
    const double gx_max = cells_x(), gy_max = cells_y();
    // Clip t ∈ [0, 1] to the grid's footprint (Liang–Barsky).
    double t_in = 0.0, t_out = 1.0;
    auto clip = [&](double g0, double dg, double hi) {
        if (dg == 0.0) return g0 >= 0.0 && g0 <= hi;
        double ta = (0.0 - g0) / dg, tb = (hi - g0) / dg;
        if (ta > tb) std::swap(ta, tb);
        t_in = std::max(t_in, ta);
        t_out = std::min(t_out, tb);
        return t_in <= t_out;
    };
    if (!clip(gx0, dgx, gx_max) || !clip(gy0, dgy, gy_max)) return std::nullopt;

    // Start cell: the one at the clip's entry point. On a cell line while moving toward lower
    // indices this is the cell being left, visited with an empty interval; harmless.
    const double sx = gx0 + dgx * t_in, sy = gy0 + dgy * t_in;
    int ix = std::clamp(static_cast<int>(std::floor(sx)), 0, cells_x() - 1);
    int iy = std::clamp(static_cast<int>(std::floor(sy)), 0, cells_y() - 1);
    const int step_x = dgx > 0 ? 1 : (dgx < 0 ? -1 : 0);
    const int step_y = dgy > 0 ? 1 : (dgy < 0 ? -1 : 0);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double delta_x = step_x ? 1.0 / std::abs(dgx) : kInf;
    const double delta_y = step_y ? 1.0 / std::abs(dgy) : kInf;
    double next_x = step_x > 0 ? (ix + 1 - gx0) / dgx : (step_x < 0 ? (ix - gx0) / dgx : kInf);
    double next_y = step_y > 0 ? (iy + 1 - gy0) / dgy : (step_y < 0 ? (iy - gy0) / dgy : kInf);
    double t_cell = t_in;
    const double top_y = (rows_ - 1) * s;
    const double slack = 1e-9 * (1.0 + std::abs(from.z()) + std::abs(dir.z()));
    while (true) {
        const double t_leave = std::min({next_x, next_y, t_out});
        const std::size_t c = cell_index(ix, iy);
        const CellHeights h(height_mm_.data() + index(ix, iy), columns_);
        if (h.valid) {
            const double za = from.z() + dir.z() * t_cell, zb = from.z() + dir.z() * t_leave;
            const double z0 = h.lo, z1 = h.hi;
            if (std::max(za, zb) >= z0 - slack && std::min(za, zb) <= z1 + slack) {
                const double x0 = ix * s, x1 = x0 + s, y1 = top_y - iy * s, y0 = y1 - s;
                const Vec3 tl(x0, y1, h.tl), tr(x1, y1, h.tr), bl(x0, y0, h.bl), br(x1, y0, h.br);
                const double ta = segment_triangle(from, dir, tl, br, tr);
                const double tb = segment_triangle(from, dir, tl, bl, br);
                if (ta >= 0.0 || tb >= 0.0) {
                    const bool first = ta >= 0.0 && (tb < 0.0 || ta <= tb);
                    const double t = first ? ta : tb;
                    SurfacePoint out;
                    out.triangle = static_cast<int>(2 * c + (first ? 0 : 1));
                    out.point_mm = from + t * dir;
                    out.distance_mm = t * dir.norm();
                    out.normal = triangle(out.triangle).normal;
                    return out;
                }
            }
        }
        if (t_leave >= t_out) break;
        if (next_x <= next_y) {
            ix += step_x;
            next_x += delta_x;
        } else {
            iy += step_y;
            next_y += delta_y;
        }
        if (ix < 0 || ix >= cells_x() || iy < 0 || iy >= cells_y()) break;
        t_cell = t_leave;
    }
    return std::nullopt;
}

}  // namespace videt::relief
