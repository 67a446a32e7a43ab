#pragma once
// ExplorationPath: the lateral path (x, y in mm, relief frame) along which the virtual user's
// hand moves over the model at a steady speed — a raster (boustrophedon) over a rectangle, a
// straight line (one across a row of the relief, or any), or a polyline read from a file. Past its end the hand turns back along it
// (there and back, forever), so the motion never jumps.
// Limits, each a clear error beyond it: at most kMaxPathPoints points (a path file's, or a
// raster's two a line), a path file of at most kMaxPathFileBytes, raster lines at least
// kMinRasterSpacingMm apart (a fingertip feels nothing finer), a finite length. Lookups along
// the path are binary searches, O(log points); for_each_sample walks it once.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace videt::haptics {

using Vec2 = Eigen::Vector2d;

inline constexpr std::int64_t kMaxPathPoints = 1'000'000;
inline constexpr std::int64_t kMaxPathFileBytes = std::int64_t{64} << 20;  // 64 MiB
inline constexpr double kMinRasterSpacingMm = 0.1;

// Where parse lays a path: the relief's extent, the inset from its border, a raster's spacing (mm).
struct PathArea {
    double extent_x_mm = 0.0, extent_y_mm = 0.0;
    double margin_mm = 0.0;
    double raster_spacing_mm = 20.0;
};

class ExplorationPath {
public:
    // Lines parallel to x, from the top (y_max) down, `spacing_mm` apart, alternating direction.
    // Throws videt::ParameterError naming `ExplorationPath::raster_spacing_mm` for a spacing
    // below kMinRasterSpacingMm or one that needs more than kMaxPathPoints points.
    static ExplorationPath raster(double x_min_mm, double y_min_mm, double x_max_mm, double y_max_mm, double spacing_mm);
    static ExplorationPath line(const Vec2& from_mm, const Vec2& to_mm);
    // A text file of points "x y" or "x,y" in mm, one per line; blank lines and lines starting
    // with '#' are skipped. Throws videt::Error naming the file (and the line) on bad input, a
    // file larger than kMaxPathFileBytes or more than kMaxPathPoints points.
    static ExplorationPath from_file(const std::string& path);
    // The path grammar, over a relief x ∈ [0, area.extent_x_mm], y ∈ [0, area.extent_y_mm]:
    //  - "row:F": a line across at fraction F ∈ [0, 1] of the height from the top (y = extent_y ·
    //    (1 − F)), from x = margin to extent_x − margin;
    //  - "raster": the raster over the rectangle inset by the margin, raster_spacing_mm apart;
    //  - "line:X0,Y0,X1,Y1" (mm) or a path file (from_file).
    // Throws videt::Error naming `option` on a bad specification.
    static ExplorationPath parse(const std::string& spec, const PathArea& area, const std::string& option = "path");
    // Whether parse reads `spec` as a path file (it is none of the other forms).
    static bool names_file(const std::string& spec);

    explicit ExplorationPath(std::vector<Vec2> points);  // at least 2 points, not all equal

    double length_mm() const { return cumulative_.back(); }
    // The hand's point after travelling `distance_mm` (there and back along the polyline).
    Vec2 at(double distance_mm) const;
    // Unit direction of travel there.
    Vec2 direction(double distance_mm) const;
    // Calls visit(at(d)) for n distances d evenly spread from 0 to the length, both ends
    // included: n = length / step_mm + 1 (at least 2), or max_samples (>= 2) when that is more,
    // and then also for every point of the path. One walk along it: O(points + n).
    void for_each_sample(double step_mm, std::int64_t max_samples, const std::function<void(const Vec2&)>& visit) const;
    const std::vector<Vec2>& points() const { return points_; }

private:
    double fold(double distance_mm, bool& backward) const;
    int segment_of(double along_mm) const;
    Vec2 point_on(int segment, double along_mm) const;
    std::vector<Vec2> points_;
    std::vector<double> cumulative_;
};

}  // namespace videt::haptics
