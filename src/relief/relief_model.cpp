// Building the relief model: sample the disparity on the grid, fill or drop invalid samples,
// map disparity to height, then derive the per-cell and per-vertex arrays the queries and the
// exporters read. One pass per array, no allocation per sample or triangle.
#include "videt/relief/relief_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "videt/error.hpp"

namespace videt::relief {
namespace {

constexpr float kInvalid = std::numeric_limits<float>::infinity();

std::string number(double v) {
    char text[64];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// Fills each run of invalid samples along a line from its smaller-disparity end (the background
// side). A line with no valid sample stays invalid. Returns how many samples it filled.
std::int64_t fill_line(float* first, int count, std::ptrdiff_t stride) {
    std::int64_t filled = 0;
    int i = 0;
    while (i < count) {
        if (first[i * stride] < kInvalid) {
            ++i;
            continue;
        }
        const int run_begin = i;
        while (i < count && !(first[i * stride] < kInvalid)) ++i;
        if (run_begin == 0 && i == count) break;
        const float before = run_begin > 0 ? first[(run_begin - 1) * stride] : kInvalid;
        const float after = i < count ? first[i * stride] : kInvalid;
        const float value = std::min(before, after);
        for (int k = run_begin; k < i; ++k) first[k * stride] = value;
        filled += i - run_begin;
    }
    return filled;
}

}  // namespace

void ReliefParams::validate() const {
    if (step_px < 1) throw Error("--step: must be at least 1 px (got " + std::to_string(step_px) + ")");
    if (!(width_mm > 0.0) || !std::isfinite(width_mm))
        throw Error("--width-mm: must be a positive number of mm (got " + number(width_mm) + ")");
    if (!(height_mm > 0.0) || !std::isfinite(height_mm))
        throw Error("--height-mm: must be a positive number of mm (got " + number(height_mm) + ")");
    if (!(mapping.compression > 0.0) || !std::isfinite(mapping.compression))
        throw Error("--compression: must be positive (got " + number(mapping.compression) + ")");
    if (!(mapping.focal_baseline_px_mm >= 0.0) || !std::isfinite(mapping.focal_baseline_px_mm))
        throw Error("--focal-baseline: must be positive px·mm, or 0 when unknown (got " +
                    number(mapping.focal_baseline_px_mm) + ")");
    if (mapping.fixed_range &&
        !(mapping.disparity_min_px >= 0.0 && mapping.disparity_max_px > mapping.disparity_min_px &&
          std::isfinite(mapping.disparity_max_px)))
        throw Error("--disparity-range: needs 0 <= min < max px (got " + number(mapping.disparity_min_px) +
                    ", " + number(mapping.disparity_max_px) + ")");
}

ReliefModel ReliefModel::build(const ImageF32& disparity_px, const ReliefParams& params) {
    params.validate();
    if (disparity_px.channels() != 1)
        throw Error("disparity map: must have 1 channel (has " + std::to_string(disparity_px.channels()) + ")");
    const int width = disparity_px.width();
    const int height = disparity_px.height();
    const int step = params.step_px;
    if (width < 1 || height < 1 || (width - 1) / step < 1 || (height - 1) / step < 1)
        throw Error("disparity map: " + std::to_string(width) + "x" + std::to_string(height) +
                    " is too small for --step " + std::to_string(step) + " (needs 2x2 samples)");

    ReliefModel m;
    m.columns_ = (width - 1) / step + 1;
    m.rows_ = (height - 1) / step + 1;
    m.step_px_ = step;
    m.source_width_ = width;
    m.source_height_ = height;
    m.spacing_mm_ = params.width_mm / (m.columns_ - 1);
    const int cols = m.columns_;
    const int rows = m.rows_;
    const std::size_t n = static_cast<std::size_t>(cols) * rows;
    ReliefStats& stats = m.stats_;
    stats.columns = cols;
    stats.rows = rows;
    stats.samples = static_cast<std::int64_t>(n);

    // Sample, marking invalid as +inf; note the valid range.
    m.disparity_px_.resize(n);
    float d_min = kInvalid, d_max = -kInvalid, d_min_positive = kInvalid;
    std::int64_t invalid = 0;
    for (int j = 0; j < rows; ++j) {
        const float* src = disparity_px.row(j * step);
        float* dst = m.disparity_px_.data() + static_cast<std::size_t>(j) * cols;
        for (int i = 0; i < cols; ++i) {
            const float d = src[static_cast<std::size_t>(i) * step];
            if (d >= 0.0f && d < kInvalid) {
                dst[i] = d;
                d_min = std::min(d_min, d);
                d_max = std::max(d_max, d);
                if (d > 0.0f) d_min_positive = std::min(d_min_positive, d);
            } else {
                dst[i] = kInvalid;
                ++invalid;
            }
        }
    }
    stats.invalid_samples = invalid;

    m.height_mm_.assign(n, 0.0f);
    m.normal_.assign(3 * n, 0.0f);
    m.vertex_used_.assign(n, 0);
    const int cx = cols - 1, cy = rows - 1;
    const std::size_t cells = static_cast<std::size_t>(cx) * cy;
    m.cell_valid_.assign(cells, 0);
    m.cell_z_range_.assign(2 * cells, 0.0f);
    if (invalid == stats.samples) {
        stats.dropped_cells = static_cast<std::int64_t>(cells);
        m.curve_ = HeightCurve(params.mapping.kind, 0.0, 0.0, params.height_mm, params.mapping.compression);
        return m;  // empty: no valid disparity at all
    }

    if (invalid > 0 && params.invalid == InvalidSamples::fill_background) {
        float* d = m.disparity_px_.data();
        for (int j = 0; j < rows; ++j) stats.filled_samples += fill_line(d + static_cast<std::size_t>(j) * cols, cols, 1);
        if (stats.filled_samples < invalid)  // whole rows were invalid: fill them along columns
            for (int i = 0; i < cols; ++i) stats.filled_samples += fill_line(d + i, rows, cols);
    }

    // Disparity → height.
    double range_min = d_min, range_max = d_max;
    if (params.mapping.fixed_range) {
        range_min = params.mapping.disparity_min_px;
        range_max = params.mapping.disparity_max_px;
    }
    if (params.mapping.kind == HeightMapKind::depth && !(range_min > 0.0))
        range_min = d_min_positive < kInvalid ? d_min_positive : 0.0;
    m.curve_ = HeightCurve(params.mapping.kind, range_min, range_max, params.height_mm, params.mapping.compression);
    for (std::size_t k = 0; k < n; ++k) {
        const float d = m.disparity_px_[k];
        if (d < kInvalid) m.height_mm_[k] = m.curve_.height_mm(d);
    }

    // Cells: validity, z range, and area-weighted face normals summed into the vertices.
    // Upper-right triangle (TL, BR, TR): n ∝ (hTL − hTR, hBR − hTR, s);
    // lower-left triangle (TL, BL, BR): n ∝ (hBL − hBR, hBL − hTL, s) — |n| ∝ area.
    const float s = static_cast<float>(m.spacing_mm_);
    const float* h = m.height_mm_.data();
    const float* d = m.disparity_px_.data();
    float* nrm = m.normal_.data();
    std::int64_t kept = 0;
    for (int j = 0; j < cy; ++j) {
        const std::size_t top = static_cast<std::size_t>(j) * cols;
        const std::size_t bottom = top + cols;
        std::uint8_t* valid_row = m.cell_valid_.data() + static_cast<std::size_t>(j) * cx;
        float* range_row = m.cell_z_range_.data() + 2 * static_cast<std::size_t>(j) * cx;
        for (int i = 0; i < cx; ++i) {
            const std::size_t tl = top + i, tr = tl + 1, bl = bottom + i, br = bl + 1;
            if (!(d[tl] < kInvalid && d[tr] < kInvalid && d[bl] < kInvalid && d[br] < kInvalid)) continue;
            valid_row[i] = 1;
            ++kept;
            const float htl = h[tl], htr = h[tr], hbl = h[bl], hbr = h[br];
            range_row[2 * i] = std::min(std::min(htl, htr), std::min(hbl, hbr));
            range_row[2 * i + 1] = std::max(std::max(htl, htr), std::max(hbl, hbr));
            const float ur_x = htl - htr, ur_y = hbr - htr;
            const float ll_x = hbl - hbr, ll_y = hbl - htl;
            float* ntl = nrm + 3 * tl;
            float* ntr = nrm + 3 * tr;
            float* nbl = nrm + 3 * bl;
            float* nbr = nrm + 3 * br;
            ntl[0] += ur_x + ll_x, ntl[1] += ur_y + ll_y, ntl[2] += 2 * s;
            nbr[0] += ur_x + ll_x, nbr[1] += ur_y + ll_y, nbr[2] += 2 * s;
            ntr[0] += ur_x, ntr[1] += ur_y, ntr[2] += s;
            nbl[0] += ll_x, nbl[1] += ll_y, nbl[2] += s;
        }
    }
    stats.dropped_cells = static_cast<std::int64_t>(cells) - kept;
    stats.triangles = 2 * kept;

    // Normalise vertex normals; a vertex is used when some valid triangle touched it (z > 0).
    std::int64_t used = 0;
    float z_lo = kInvalid, z_hi = -kInvalid;
    int i_lo = cols, i_hi = -1, j_lo = rows, j_hi = -1;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            const std::size_t k = static_cast<std::size_t>(j) * cols + i;
            float* v = nrm + 3 * k;
            if (!(v[2] > 0.0f)) continue;
            const float inv = 1.0f / std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            v[0] *= inv, v[1] *= inv, v[2] *= inv;
            m.vertex_used_[k] = 1;
            ++used;
            z_lo = std::min(z_lo, h[k]);
            z_hi = std::max(z_hi, h[k]);
            i_lo = std::min(i_lo, i), i_hi = std::max(i_hi, i);
            j_lo = std::min(j_lo, j), j_hi = std::max(j_hi, j);
        }
    }
    stats.vertices = used;
    if (used > 0) {
        m.bounds_.min_mm = Vec3(i_lo * m.spacing_mm_, (rows - 1 - j_hi) * m.spacing_mm_, z_lo);
        m.bounds_.max_mm = Vec3(i_hi * m.spacing_mm_, (rows - 1 - j_lo) * m.spacing_mm_, z_hi);
    }
    return m;
}

Vec3 ReliefModel::vertex_mm(int i, int j) const {
    return Vec3(i * spacing_mm_, (rows_ - 1 - j) * spacing_mm_, height_mm_[index(i, j)]);
}

Vec3 ReliefModel::vertex_normal(int i, int j) const {
    const float* v = normal_.data() + 3 * index(i, j);
    return Vec3(v[0], v[1], v[2]);
}

Triangle ReliefModel::triangle(int t) const {
    const int c = t >> 1;
    const int i = c % cells_x(), j = c / cells_x();
    Triangle tri;
    const Vec3 tl = vertex_mm(i, j), tr = vertex_mm(i + 1, j), bl = vertex_mm(i, j + 1), br = vertex_mm(i + 1, j + 1);
    if ((t & 1) == 0) {
        tri.vertex_mm[0] = tl, tri.vertex_mm[1] = br, tri.vertex_mm[2] = tr;
        tri.normal = Vec3(tl.z() - tr.z(), br.z() - tr.z(), spacing_mm_).normalized();
    } else {
        tri.vertex_mm[0] = tl, tri.vertex_mm[1] = bl, tri.vertex_mm[2] = br;
        tri.normal = Vec3(bl.z() - br.z(), bl.z() - tl.z(), spacing_mm_).normalized();
    }
    return tri;
}

}  // namespace videt::relief
