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
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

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

// Throws videt::Error unless a width × height map makes a grid of 2x2 to kMaxReliefGridPoints
// samples at `step` px.
void check_grid(int width, int height, int step) {
    if (width < 1 || height < 1 || (width - 1) / step < 1 || (height - 1) / step < 1)
        throw Error("disparity map: " + std::to_string(width) + "x" + std::to_string(height) +
                    " is too small for --step " + std::to_string(step) + " (needs 2x2 samples)");
    const std::int64_t points = std::int64_t{(width - 1) / step + 1} * ((height - 1) / step + 1);
    if (points > kMaxReliefGridPoints)
        throw Error("disparity map: " + std::to_string(width) + "x" + std::to_string(height) + " at --step " +
                    std::to_string(step) + " gives " + std::to_string(points) + " grid points, more than the limit of " +
                    std::to_string(kMaxReliefGridPoints) + " (use a larger step)");
}

// The same, and the map must be 1-channel.
void check_source(const ImageF32& disparity_px, int step) {
    if (disparity_px.channels() != 1)
        throw Error("disparity map: must have 1 channel (has " + std::to_string(disparity_px.channels()) + ")");
    check_grid(disparity_px.width(), disparity_px.height(), step);
}

// What sampling found: the range of the valid disparities (px) and the count of invalid samples.
struct SampledRange {
    float min = kInvalid, max = -kInvalid, min_positive = kInvalid;
    std::int64_t invalid = 0;
};

// Samples the map every `step` px into the cols x rows grid `out` (row-major), +inf where the
// disparity is invalid (negative, +inf or NaN).
SampledRange sample_grid(const ImageF32& disparity_px, int step, int cols, int rows, float* out) {
    SampledRange range;
    for (int j = 0; j < rows; ++j) {
        const float* src = disparity_px.row(j * step);
        float* dst = out + static_cast<std::size_t>(j) * cols;
        for (int i = 0; i < cols; ++i) {
            const float d = src[static_cast<std::size_t>(i) * step];
            if (d >= 0.0f && d < kInvalid) {
                dst[i] = d;
                range.min = std::min(range.min, d);
                range.max = std::max(range.max, d);
                if (d > 0.0f) range.min_positive = std::min(range.min_positive, d);
            } else {
                dst[i] = kInvalid;
                ++range.invalid;
            }
        }
    }
    return range;
}

// Fills the `invalid` samples of the cols x rows grid from the background side: along the rows,
// then along the columns where whole rows were invalid. Returns how many it filled.
std::int64_t fill_background(float* d, int cols, int rows, std::int64_t invalid) {
    std::int64_t filled = 0;
    for (int j = 0; j < rows; ++j) filled += fill_line(d + static_cast<std::size_t>(j) * cols, cols, 1);
    if (filled < invalid)
        for (int i = 0; i < cols; ++i) filled += fill_line(d + i, rows, cols);
    return filled;
}

// The disparity → height curve over the sampled range, or the options' fixed one; a depth
// mapping whose range starts at 0 px (infinite depth) starts at the smallest positive sample.
HeightCurve height_curve_for(const SampledRange& sampled, const ReliefParams& params) {
    double range_min = sampled.min, range_max = sampled.max;
    if (params.mapping.fixed_range) {
        range_min = params.mapping.disparity_min_px;
        range_max = params.mapping.disparity_max_px;
    }
    if (params.mapping.kind == HeightMapKind::depth && !(range_min > 0.0))
        range_min = sampled.min_positive < kInvalid ? sampled.min_positive : 0.0;
    const HeightMapOptions& m = params.mapping;
    if (m.depth_scale > 0.0 && range_max > 0.0 && range_min > 0.0) {
        // Metric: the depth curve over [z_near, z_far] with H = scale · (z_far − z_near), so that
        // h = scale · (z_far − z) mm exactly.
        const double fb = m.focal_baseline_px_mm, z_near = fb / range_max;
        const double z_far = m.depth_range_mm > 0.0 ? std::min(z_near + m.depth_range_mm, fb / range_min) : fb / range_min;
        return HeightCurve(HeightMapKind::depth, fb / z_far, range_max, m.depth_scale * (z_far - z_near), m.compression);
    }
    return HeightCurve(params.mapping.kind, range_min, range_max, params.height_mm, params.mapping.compression);
}

// Extent of heights, mm.
struct HeightRange {
    float lo = kInvalid, hi = -kInvalid;
};

// height[k] = curve(disparity[k]) for the n samples, NaN where the disparity is still invalid.
HeightRange map_heights(const HeightCurve& curve, const float* disparity, float* height, std::size_t n) {
    HeightRange range;
    for (std::size_t k = 0; k < n; ++k) {
        if (disparity[k] < kInvalid) {
            const float z = curve.height_mm(disparity[k]);
            height[k] = z;
            range.lo = std::min(range.lo, z);
            range.hi = std::max(range.hi, z);
        } else {
            height[k] = kNaN;
        }
    }
    return range;
}

// Cells of the model whose four corners are valid.
std::int64_t count_valid_cells(const ReliefModel& m) {
    std::int64_t kept = 0;
    for (int j = 0; j < m.rows() - 1; ++j)
        for (int i = 0; i < m.columns() - 1; ++i) kept += m.cell_valid(i, j);
    return kept;
}

// The vertices that valid triangles use: how many, and their bounding box (mm).
struct UsedVertices {
    std::int64_t count = 0;
    Bounds bounds;
};

UsedVertices used_vertices(const ReliefModel& m) {
    const int cols = m.columns(), rows = m.rows();
    UsedVertices used;
    float z_lo = kInvalid, z_hi = -kInvalid;
    int i_lo = cols, i_hi = -1, j_lo = rows, j_hi = -1;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            if (!m.vertex_valid(i, j)) continue;
            ++used.count;
            const auto z = static_cast<float>(m.vertex_height_mm(i, j));
            z_lo = std::min(z_lo, z);
            z_hi = std::max(z_hi, z);
            i_lo = std::min(i_lo, i), i_hi = std::max(i_hi, i);
            j_lo = std::min(j_lo, j), j_hi = std::max(j_hi, j);
        }
    }
    const double s = m.spacing_mm();
    used.bounds.min_mm = Vec3(i_lo * s, (rows - 1 - j_hi) * s, z_lo);
    used.bounds.max_mm = Vec3(i_hi * s, (rows - 1 - j_lo) * s, z_hi);
    return used;
}

}  // namespace

void ReliefParams::validate() const {
    if (step_px < 1) throw ParameterError("ReliefParams::step_px", "must be at least 1 px (got " + std::to_string(step_px) + ")");
    if (!(width_mm > 0.0) || !std::isfinite(width_mm))
        throw ParameterError("ReliefParams::width_mm", "must be a positive number of mm (got " + number(width_mm) + ")");
    if (!(height_mm > 0.0) || !std::isfinite(height_mm))
        throw ParameterError("ReliefParams::height_mm", "must be a positive number of mm (got " + number(height_mm) + ")");
    if (!(mapping.compression > 0.0) || !std::isfinite(mapping.compression))
        throw ParameterError("HeightMapOptions::compression", "must be positive (got " + number(mapping.compression) + ")");
    if (!(mapping.focal_baseline_px_mm >= 0.0) || !std::isfinite(mapping.focal_baseline_px_mm))
        throw ParameterError("HeightMapOptions::focal_baseline_px_mm", "must be positive px·mm, or 0 when unknown (got " +
                                                                        number(mapping.focal_baseline_px_mm) + ")");
    if (!(mapping.depth_scale >= 0.0) || !std::isfinite(mapping.depth_scale))
        throw ParameterError("HeightMapOptions::depth_scale", "must be a positive scale, or 0 (got " + number(mapping.depth_scale) + ")");
    if (!(mapping.depth_range_mm >= 0.0) || !std::isfinite(mapping.depth_range_mm))
        throw ParameterError("HeightMapOptions::depth_range_mm", "must be a positive depth in mm, or 0 (got " +
                                                                   number(mapping.depth_range_mm) + ")");
    if (mapping.depth_scale > 0.0 && (mapping.kind != HeightMapKind::depth || !(mapping.focal_baseline_px_mm > 0.0)))
        throw ParameterError("HeightMapOptions::depth_scale", "needs the depth mapping and f·B (focal_baseline_px_mm)");
    if (mapping.fixed_range &&
        !(mapping.disparity_min_px >= 0.0 && mapping.disparity_max_px > mapping.disparity_min_px &&
          std::isfinite(mapping.disparity_max_px)))
        throw ParameterError("HeightMapOptions::disparity_range", "needs 0 <= min < max px (got " +
                                                                   number(mapping.disparity_min_px) + ", " +
                                                                   number(mapping.disparity_max_px) + ")");
}

ReliefExtents relief_extents(const ReliefParams& params, int width, int height) {
    params.validate();
    check_grid(width, height, params.step_px);
    // As rebuild lays the grid out: the spacing first, then the extents from it.
    const int columns = (width - 1) / params.step_px + 1, rows = (height - 1) / params.step_px + 1;
    const double spacing_mm = params.width_mm / (columns - 1);
    return {spacing_mm * (columns - 1), spacing_mm * (rows - 1)};
}

ReliefModel ReliefModel::build(const ImageF32& disparity_px, const ReliefParams& params) {
    ReliefModel m;
    m.rebuild(disparity_px, params);
    return m;
}

void ReliefModel::rebuild(const ImageF32& disparity_px, const ReliefParams& params) {
    params.validate();
    check_source(disparity_px, params.step_px);

    // Everything is checked: from here on only this model changes. Its vectors keep their
    // storage when the size is unchanged, so rebuilding a model allocates nothing.
    const int width = disparity_px.width(), height = disparity_px.height(), step = params.step_px;
    stats_ = ReliefStats{};
    bounds_ = Bounds{};
    columns_ = (width - 1) / step + 1;
    rows_ = (height - 1) / step + 1;
    step_px_ = step;
    source_width_ = width;
    source_height_ = height;
    spacing_mm_ = params.width_mm / (columns_ - 1);
    const std::size_t n = static_cast<std::size_t>(columns_) * rows_;
    stats_.columns = columns_;
    stats_.rows = rows_;
    stats_.samples = static_cast<std::int64_t>(n);
    const std::int64_t cells = static_cast<std::int64_t>(cells_x()) * cells_y();

    disparity_px_.resize(n);
    const SampledRange sampled = sample_grid(disparity_px, step, columns_, rows_, disparity_px_.data());
    stats_.invalid_samples = sampled.invalid;
    height_mm_.resize(n);
    if (sampled.invalid == stats_.samples) {  // no valid disparity at all: an empty model
        std::fill(height_mm_.begin(), height_mm_.end(), kNaN);
        stats_.dropped_cells = cells;
        curve_ = HeightCurve(params.mapping.kind, 0.0, 0.0, params.height_mm, params.mapping.compression);
        return;
    }
    if (sampled.invalid > 0 && params.invalid == InvalidSamples::fill_background)
        stats_.filled_samples = fill_background(disparity_px_.data(), columns_, rows_, sampled.invalid);

    curve_ = height_curve_for(sampled, params);
    const HeightRange z = map_heights(curve_, disparity_px_.data(), height_mm_.data(), n);
    if (stats_.filled_samples == sampled.invalid) {  // every cell is valid and every vertex used
        stats_.triangles = 2 * cells;
        stats_.vertices = stats_.samples;
        bounds_.min_mm = Vec3(0.0, 0.0, z.lo);
        bounds_.max_mm = Vec3(extent_x_mm(), extent_y_mm(), z.hi);
        return;
    }

    // Some cells are dropped: count them, and find the vertices still used and their extent.
    const std::int64_t kept = count_valid_cells(*this);
    stats_.dropped_cells = cells - kept;
    stats_.triangles = 2 * kept;
    if (kept == 0) return;
    const UsedVertices used = used_vertices(*this);
    stats_.vertices = used.count;
    bounds_ = used.bounds;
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
