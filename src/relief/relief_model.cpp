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
    ReliefModel m;
    m.rebuild(disparity_px, params);
    return m;
}

void ReliefModel::rebuild(const ImageF32& disparity_px, const ReliefParams& params) {
    params.validate();
    if (disparity_px.channels() != 1)
        throw Error("disparity map: must have 1 channel (has " + std::to_string(disparity_px.channels()) + ")");
    const int width = disparity_px.width();
    const int height = disparity_px.height();
    const int step = params.step_px;
    if (width < 1 || height < 1 || (width - 1) / step < 1 || (height - 1) / step < 1)
        throw Error("disparity map: " + std::to_string(width) + "x" + std::to_string(height) +
                    " is too small for --step " + std::to_string(step) + " (needs 2x2 samples)");

    // Everything is checked: from here on only this model changes. Its vectors keep their
    // storage when the size is unchanged, so rebuilding a model allocates nothing.
    ReliefModel& m = *this;
    m.stats_ = ReliefStats{};
    m.bounds_ = Bounds{};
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

    const int cx = cols - 1, cy = rows - 1;
    const std::int64_t cells = static_cast<std::int64_t>(cx) * cy;
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    m.height_mm_.resize(n);
    if (invalid == stats.samples) {  // no valid disparity at all: an empty model
        std::fill(m.height_mm_.begin(), m.height_mm_.end(), kNaN);
        stats.dropped_cells = cells;
        m.curve_ = HeightCurve(params.mapping.kind, 0.0, 0.0, params.height_mm, params.mapping.compression);
        return;
    }

    std::int64_t still_invalid = invalid;
    if (invalid > 0 && params.invalid == InvalidSamples::fill_background) {
        float* d = m.disparity_px_.data();
        for (int j = 0; j < rows; ++j) stats.filled_samples += fill_line(d + static_cast<std::size_t>(j) * cols, cols, 1);
        if (stats.filled_samples < invalid)  // whole rows were invalid: fill them along columns
            for (int i = 0; i < cols; ++i) stats.filled_samples += fill_line(d + i, rows, cols);
        still_invalid = invalid - stats.filled_samples;
    }

    // Disparity → height; NaN marks the vertices left invalid.
    double range_min = d_min, range_max = d_max;
    if (params.mapping.fixed_range) {
        range_min = params.mapping.disparity_min_px;
        range_max = params.mapping.disparity_max_px;
    }
    if (params.mapping.kind == HeightMapKind::depth && !(range_min > 0.0))
        range_min = d_min_positive < kInvalid ? d_min_positive : 0.0;
    m.curve_ = HeightCurve(params.mapping.kind, range_min, range_max, params.height_mm, params.mapping.compression);
    const float* d = m.disparity_px_.data();
    float* h = m.height_mm_.data();
    float z_lo = kInvalid, z_hi = -kInvalid;
    for (std::size_t k = 0; k < n; ++k) {
        if (d[k] < kInvalid) {
            const float z = m.curve_.height_mm(d[k]);
            h[k] = z;
            z_lo = std::min(z_lo, z);
            z_hi = std::max(z_hi, z);
        } else {
            h[k] = kNaN;
        }
    }

    if (still_invalid == 0) {  // every cell is valid and every vertex used
        stats.triangles = 2 * cells;
        stats.vertices = stats.samples;
        m.bounds_.min_mm = Vec3(0.0, 0.0, z_lo);
        m.bounds_.max_mm = Vec3(m.extent_x_mm(), m.extent_y_mm(), z_hi);
        return;
    }

    // Some cells are dropped: count them, and find the vertices still used and their extent.
    std::int64_t kept = 0;
    for (int j = 0; j < cy; ++j)
        for (int i = 0; i < cx; ++i) kept += m.cell_valid(i, j);
    stats.dropped_cells = cells - kept;
    stats.triangles = 2 * kept;
    if (kept == 0) return;
    std::int64_t used = 0;
    z_lo = kInvalid, z_hi = -kInvalid;
    int i_lo = cols, i_hi = -1, j_lo = rows, j_hi = -1;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            if (!m.vertex_valid(i, j)) continue;
            ++used;
            const float z = h[static_cast<std::size_t>(j) * cols + i];
            z_lo = std::min(z_lo, z);
            z_hi = std::max(z_hi, z);
            i_lo = std::min(i_lo, i), i_hi = std::max(i_hi, i);
            j_lo = std::min(j_lo, j), j_hi = std::max(j_hi, j);
        }
    }
    stats.vertices = used;
    m.bounds_.min_mm = Vec3(i_lo * m.spacing_mm_, (rows - 1 - j_hi) * m.spacing_mm_, z_lo);
    m.bounds_.max_mm = Vec3(i_hi * m.spacing_mm_, (rows - 1 - j_lo) * m.spacing_mm_, z_hi);
}

bool ReliefModel::vertex_valid(int i, int j) const {
    if (std::isnan(height_mm_[index(i, j)])) return false;
    const int cx = cells_x(), cy = cells_y();
    return (i < cx && j < cy && cell_valid(i, j)) || (i > 0 && j < cy && cell_valid(i - 1, j)) ||
           (i < cx && j > 0 && cell_valid(i, j - 1)) || (i > 0 && j > 0 && cell_valid(i - 1, j - 1));
}

// Sum of the area-weighted normals of the valid triangles around the vertex:
// upper-right triangle (TL, BR, TR): n ∝ (hTL − hTR, hBR − hTR, s);
// lower-left triangle (TL, BL, BR): n ∝ (hBL − hBR, hBL − hTL, s); |n| ∝ area.
Vec3 ReliefModel::vertex_normal(int i, int j) const {
    const double s = spacing_mm_;
    Vec3 sum = Vec3::Zero();
    auto heights = [&](int ci, int cj, double& tl, double& tr, double& bl, double& br) {
        const float* h = height_mm_.data() + index(ci, cj);
        tl = h[0], tr = h[1], bl = h[columns_], br = h[columns_ + 1];
    };
    double tl, tr, bl, br;
    const int cx = cells_x(), cy = cells_y();
    if (i < cx && j < cy && cell_valid(i, j)) {  // the vertex is this cell's top-left: both triangles
        heights(i, j, tl, tr, bl, br);
        sum += Vec3(tl - tr + bl - br, br - tr + bl - tl, 2 * s);
    }
    if (i > 0 && j < cy && cell_valid(i - 1, j)) {  // top-right: upper-right triangle
        heights(i - 1, j, tl, tr, bl, br);
        sum += Vec3(tl - tr, br - tr, s);
    }
    if (i < cx && j > 0 && cell_valid(i, j - 1)) {  // bottom-left: lower-left triangle
        heights(i, j - 1, tl, tr, bl, br);
        sum += Vec3(bl - br, bl - tl, s);
    }
    if (i > 0 && j > 0 && cell_valid(i - 1, j - 1)) {  // bottom-right: both triangles
        heights(i - 1, j - 1, tl, tr, bl, br);
        sum += Vec3(tl - tr + bl - br, br - tr + bl - tl, 2 * s);
    }
    return sum.z() > 0 ? Vec3(sum.normalized()) : Vec3::Zero();
}

Vec3 ReliefModel::vertex_mm(int i, int j) const {
    return Vec3(i * spacing_mm_, (rows_ - 1 - j) * spacing_mm_, height_mm_[index(i, j)]);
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
