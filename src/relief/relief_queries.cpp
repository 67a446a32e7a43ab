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
    if (!cell_valid_[cell_index(ci, cj)]) return std::nullopt;
    const double htl = height_mm_[index(ci, cj)], htr = height_mm_[index(ci + 1, cj)];
    const double hbl = height_mm_[index(ci, cj + 1)], hbr = height_mm_[index(ci + 1, cj + 1)];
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
    if (!cell_valid_[c]) return std::nullopt;
    const std::size_t tl = index(ci, cj), tr = tl + 1, bl = tl + columns_, br = bl + 1;
    const double htl = height_mm_[tl], htr = height_mm_[tr], hbl = height_mm_[bl], hbr = height_mm_[br];
    const float* n = normal_.data();
    auto vn = [n](std::size_t k) { return Vec3(n[3 * k], n[3 * k + 1], n[3 * k + 2]); };
    HeightSample out;
    if (fx >= fy) {
        out.height_mm = htl + fx * (htr - htl) + fy * (hbr - htr);
        out.normal = Vec3(htl - htr, hbr - htr, spacing_mm_).normalized();
        out.smooth_normal = ((1.0 - fx) * vn(tl) + (fx - fy) * vn(tr) + fy * vn(br)).normalized();
        out.triangle = static_cast<int>(2 * c);
    } else {
        out.height_mm = htl + fy * (hbl - htl) + fx * (hbr - hbl);
        out.normal = Vec3(hbl - hbr, hbl - htl, spacing_mm_).normalized();
        out.smooth_normal = ((1.0 - fy) * vn(tl) + (fy - fx) * vn(bl) + fx * vn(br)).normalized();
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
        const std::size_t c = cell_index(i, j);
        if (!cell_valid_[c]) return;
        const double x0 = i * s, x1 = x0 + s, y1 = top_y - j * s, y0 = y1 - s;
        const double z0 = cell_z_range_[2 * c], z1 = cell_z_range_[2 * c + 1];
        const double box2 = sq(std::max({x0 - p.x(), 0.0, p.x() - x1})) + sq(std::max({y0 - p.y(), 0.0, p.y() - y1})) +
                            sq(std::max({z0 - p.z(), 0.0, p.z() - z1}));
        if (box2 > best2) return;
        const Vec3 tl(x0, y1, height_mm_[index(i, j)]), tr(x1, y1, height_mm_[index(i + 1, j)]);
        const Vec3 bl(x0, y0, height_mm_[index(i, j + 1)]), br(x1, y0, height_mm_[index(i + 1, j + 1)]);
        const Vec3 q0 = closest_on_triangle(p, tl, br, tr);
        const double d0 = (q0 - p).squaredNorm();
        if (d0 <= best2) best2 = d0, best_t = static_cast<int>(2 * c), best_point = q0;
        const Vec3 q1 = closest_on_triangle(p, tl, bl, br);
        const double d1 = (q1 - p).squaredNorm();
        if (d1 < best2 || (d1 == best2 && best_t < 0))
            best2 = d1, best_t = static_cast<int>(2 * c + 1), best_point = q1;
    };
    // Rings of cells around p's cell, nearest first; ring k is at least (k − 1)·s away in xy.
    const int k_max = std::max({ci - i_lo, i_hi - ci, cj - j_lo, j_hi - cj});
    for (int k = 0; k <= k_max; ++k) {
        if (k >= 2 && sq((k - 1) * s) > best2) break;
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
        const double far_y2 = std::max(sq(p.y() - y0), sq(p.y() - y1));
        for (int i = i_lo; i <= i_hi; ++i) {
            const std::size_t c = cell_index(i, j);
            if (!cell_valid_[c]) continue;
            const double x0 = i * s, x1 = x0 + s;
            const double z0 = cell_z_range_[2 * c], z1 = cell_z_range_[2 * c + 1];
            const double near2 = sq(std::max({x0 - p.x(), 0.0, p.x() - x1})) + near_y2 +
                                 sq(std::max({z0 - p.z(), 0.0, p.z() - z1}));
            if (near2 > r2) continue;
            const double far2 = std::max(sq(p.x() - x0), sq(p.x() - x1)) + far_y2 +
                                std::max(sq(p.z() - z0), sq(p.z() - z1));
            const int t0 = static_cast<int>(2 * c);
            if (far2 <= r2) {  // the whole box is within the radius
                out.push_back(t0);
                out.push_back(t0 + 1);
                continue;
            }
            const Vec3 tl(x0, y1, height_mm_[index(i, j)]), tr(x1, y1, height_mm_[index(i + 1, j)]);
            const Vec3 bl(x0, y0, height_mm_[index(i, j + 1)]), br(x1, y0, height_mm_[index(i + 1, j + 1)]);
            if ((closest_on_triangle(p, tl, br, tr) - p).squaredNorm() <= r2) out.push_back(t0);
            if ((closest_on_triangle(p, tl, bl, br) - p).squaredNorm() <= r2) out.push_back(t0 + 1);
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
        if (cell_valid_[c]) {
            const double za = from.z() + dir.z() * t_cell, zb = from.z() + dir.z() * t_leave;
            const double z0 = cell_z_range_[2 * c], z1 = cell_z_range_[2 * c + 1];
            if (std::max(za, zb) >= z0 - slack && std::min(za, zb) <= z1 + slack) {
                const double x0 = ix * s, x1 = x0 + s, y1 = top_y - iy * s, y0 = y1 - s;
                const Vec3 tl(x0, y1, height_mm_[index(ix, iy)]), tr(x1, y1, height_mm_[index(ix + 1, iy)]);
                const Vec3 bl(x0, y0, height_mm_[index(ix, iy + 1)]), br(x1, y0, height_mm_[index(ix + 1, iy + 1)]);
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
