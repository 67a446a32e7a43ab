#pragma once
// ReliefModel: the bas-relief triangle model of a disparity map, in millimetres — the single
// source that the haptic side queries and that every export writes.
//
// Frame: x to the right, y up (flipped from image rows), z toward the user (the finger comes
// from +z); nearer = higher. The model spans x ∈ [0, width_mm], y ∈ [0, (rows − 1) · spacing_mm],
// z ∈ [0, height_mm] (the surface; exports may add a base below z = 0).
//
// Grid: the disparity is point-sampled every `step_px` pixels, at pixel (i·step, j·step) for
// column i ∈ [0, columns) and row j ∈ [0, rows) (row 0 = top image row = highest y); pixels
// past the last whole step on the right/bottom are not used. Vertex (i, j) lies at
//   x = i · spacing_mm,  y = (rows − 1 − j) · spacing_mm,  z = height of its disparity.
// Cell (i, j) (i < columns − 1, j < rows − 1) has corners (i, j) … (i + 1, j + 1) and two
// triangles split along the diagonal from its top-left (i, j) to its bottom-right (i + 1, j + 1):
//   triangle 2·c     = top-left, bottom-right, top-right   (upper right half)
//   triangle 2·c + 1 = top-left, bottom-left, bottom-right (lower left half)
// with c = j · (columns − 1) + i. Both are counter-clockwise seen from +z: every face normal
// has a positive z component.
//
// Invalid disparity (+inf or NaN, or negative) is either filled from the background side (the
// neighbour with the smaller disparity along the row, then along the column) or the cells
// touching it are dropped: their triangles are not valid, and queries over them find nothing.
//
// Queries are O(1) on the grid (O((r / spacing)²) cells for a search radius r), allocate
// nothing (triangles_within appends to a vector the caller reuses) and are const and
// thread-safe: a built model is immutable, so any number of threads may read it (publish it as
// std::shared_ptr<const ReliefModel>).
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products on Vec3

#include "videt/image.hpp"
#include "videt/relief/height_mapping.hpp"

namespace videt::relief {

using Vec3 = Eigen::Vector3d;

// The largest grid a model holds: 2^22 points (2048 x 2048; a 640 x 480 map at step 1 gives
// 307,200, and a finger feels nothing of a finer grid over 160 mm). Building a model, its
// exports and the haptic queries then stay within about 1 GB; a larger map needs a larger step.
inline constexpr std::int64_t kMaxReliefGridPoints = std::int64_t{1} << 22;

enum class InvalidSamples {
    fill_background,  // fill from the background side (smaller-disparity neighbour)
    drop_cells,       // drop every cell with an invalid corner
};

struct ReliefParams {
    int step_px = 1;             // grid step in pixels, ≥ 1
    double width_mm = 160.0;     // physical x extent, > 0 (y follows the image's aspect ratio)
    double height_mm = 30.0;     // relief height range, > 0: farthest = 0, nearest = height_mm
    HeightMapOptions mapping;
    InvalidSamples invalid = InvalidSamples::fill_background;

    // Throws videt::Error naming the option (--step, --width-mm, …) when a value is out of range.
    void validate() const;
};

// What building did with the samples (counts of grid samples, cells and triangles).
struct ReliefStats {
    int columns = 0, rows = 0;
    std::int64_t samples = 0;          // columns · rows
    std::int64_t invalid_samples = 0;  // samples whose disparity was invalid
    std::int64_t filled_samples = 0;   // of those, filled from the background side
    std::int64_t dropped_cells = 0;    // cells dropped for an invalid corner
    std::int64_t vertices = 0;         // vertices used by at least one valid triangle
    std::int64_t triangles = 0;        // valid triangles
};

struct Bounds {
    Vec3 min_mm = Vec3::Zero();
    Vec3 max_mm = Vec3::Zero();
};

// The surface under a point (x, y): exact on the triangle there.
struct HeightSample {
    double height_mm = 0.0;
    Vec3 normal = Vec3::UnitZ();         // unit face normal of that triangle
    Vec3 smooth_normal = Vec3::UnitZ();  // unit, vertex normals interpolated (force shading)
    int triangle = -1;
};

// A point on the surface found by closest_point or first_hit.
struct SurfacePoint {
    Vec3 point_mm = Vec3::Zero();
    Vec3 normal = Vec3::UnitZ();  // unit face normal of the triangle it lies on
    int triangle = -1;
    double distance_mm = 0.0;     // from the query point (closest_point) or from `from` (first_hit)
};

struct Triangle {
    Vec3 vertex_mm[3];  // counter-clockwise seen from +z
    Vec3 normal;        // unit face normal, z > 0
};

// The grid extent of the model a width × height disparity map makes with `params`, mm: the
// built model's extent_x_mm() and extent_y_mm(), exactly, without building it. Throws
// videt::Error as ReliefModel::build does for bad params or a map too small or too large.
struct ReliefExtents {
    double x_mm = 0.0, y_mm = 0.0;
};
ReliefExtents relief_extents(const ReliefParams& params, int width, int height);

class ReliefModel {
public:
    ReliefModel() = default;  // empty: no triangles, every query finds nothing

    // disparity_px: 1-channel float map, px; +inf / NaN / negative = invalid.
    // Throws videt::Error when params are out of range or the map is not 1-channel. A map
    // with no valid sample gives an empty model.
    static ReliefModel build(const ImageF32& disparity_px, const ReliefParams& params);
    // The same, into this model, reusing its storage: nothing is allocated when the grid size is
    // unchanged (for video: recycle a model no reader holds any more). Not while others read it.
    // On a throw the model is unchanged.
    void rebuild(const ImageF32& disparity_px, const ReliefParams& params);

    bool empty() const { return stats_.triangles == 0; }

    // --- geometry -----------------------------------------------------------------------
    int columns() const { return columns_; }
    int rows() const { return rows_; }
    int step_px() const { return step_px_; }
    double spacing_mm() const { return spacing_mm_; }
    int source_width() const { return source_width_; }    // disparity map size, px
    int source_height() const { return source_height_; }
    const HeightCurve& height_curve() const { return curve_; }
    const ReliefStats& stats() const { return stats_; }
    // Bounding box of the valid triangles' vertices (all zero when empty).
    const Bounds& bounds() const { return bounds_; }
    // Extent of the grid: x ∈ [0, extent_x_mm], y ∈ [0, extent_y_mm].
    double extent_x_mm() const { return spacing_mm_ * (columns_ > 0 ? columns_ - 1 : 0); }
    double extent_y_mm() const { return spacing_mm_ * (rows_ > 0 ? rows_ - 1 : 0); }

    // Vertex (i, j) of the grid; i < columns(), j < rows().
    // Height in mm; NaN where the vertex has no valid disparity (dropped, not filled).
    double vertex_height_mm(int i, int j) const { return height_mm_[index(i, j)]; }
    Vec3 vertex_mm(int i, int j) const;
    Vec3 vertex_normal(int i, int j) const;  // unit; zero where no valid triangle uses it
    bool vertex_valid(int i, int j) const;   // used by at least one valid triangle
    // Sampled disparity of vertex (i, j) after filling, px (+inf where invalid and unfilled).
    float vertex_disparity_px(int i, int j) const { return disparity_px_[index(i, j)]; }

    // Cell (i, j), i < columns() − 1, j < rows() − 1: are its two triangles valid?
    bool cell_valid(int i, int j) const {
        const float* h = height_mm_.data() + index(i, j);
        return !std::isnan(h[0] + h[1] + h[columns_] + h[columns_ + 1]);  // NaN marks an invalid corner
    }
    int triangle_slots() const { return 2 * cells_x() * cells_y(); }  // valid or not
    bool triangle_valid(int t) const {
        return t >= 0 && t < triangle_slots() && cell_valid((t >> 1) % cells_x(), (t >> 1) / cells_x());
    }
    Triangle triangle(int t) const;  // any slot t < triangle_slots() (NaN heights where not valid)

    // --- queries for the haptic side (all in mm, relief frame) --------------------------
    // Height of the surface under (x, y); nullopt outside the grid or over a dropped cell.
    std::optional<double> height_at(double x_mm, double y_mm) const;
    // Height, face normal and smooth normal under (x, y); nullopt where height_at is.
    std::optional<HeightSample> sample_at(double x_mm, double y_mm) const;
    // Closest point of the surface to p among triangles within radius_mm of p; nullopt if none.
    std::optional<SurfacePoint> closest_point(const Vec3& p_mm, double radius_mm) const;
    // Appends to `out` every valid triangle with a point within radius_mm of p (in grid order);
    // returns how many it appended.
    int triangles_within(const Vec3& p_mm, double radius_mm, std::vector<int>& out) const;
    // First crossing of the surface by the segment from → to (either side); nullopt if none.
    std::optional<SurfacePoint> first_hit(const Vec3& from_mm, const Vec3& to_mm) const;

private:
    int cells_x() const { return columns_ > 1 ? columns_ - 1 : 0; }
    int cells_y() const { return rows_ > 1 ? rows_ - 1 : 0; }
    std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * columns_ + i; }
    std::size_t cell_index(int i, int j) const { return static_cast<std::size_t>(j) * cells_x() + i; }
    // Cell of (x, y) clamped to the grid, and the position in it: fx from the left edge, fy
    // from the top edge, both in cell units.
    void locate(double x_mm, double y_mm, int& ci, int& cj, double& fx, double& fy) const;

    int columns_ = 0, rows_ = 0, step_px_ = 1;
    int source_width_ = 0, source_height_ = 0;
    double spacing_mm_ = 0.0;
    HeightCurve curve_;
    ReliefStats stats_;
    Bounds bounds_;
    // The whole model is these two grids; cell validity, cell height ranges and vertex
    // normals are derived from height_mm_ where needed (cheaper than storing them).
    std::vector<float> height_mm_;       // per vertex, row-major; NaN = invalid
    std::vector<float> disparity_px_;    // per vertex, after filling; +inf = invalid
};

}  // namespace videt::relief
