#pragma once
// ExplorationPath: the lateral path (x, y in mm, relief frame) along which the virtual user's
// hand moves over the model at a steady speed — a raster (boustrophedon) over a rectangle, a
// straight line, or a polyline read from a file. Past its end the hand turns back along it
// (there and back, forever), so the motion never jumps.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace videt::haptics {

using Vec2 = Eigen::Vector2d;

class ExplorationPath {
public:
    // Lines parallel to x, from the top (y_max) down, `spacing_mm` apart, alternating direction.
    static ExplorationPath raster(double x_min_mm, double y_min_mm, double x_max_mm, double y_max_mm, double spacing_mm);
    static ExplorationPath line(const Vec2& from_mm, const Vec2& to_mm);
    // A text file of points "x y" or "x,y" in mm, one per line; blank lines and lines starting
    // with '#' are skipped. Throws videt::Error naming the file and line on bad input.
    static ExplorationPath from_file(const std::string& path);
    // "raster", "line:X0,Y0,X1,Y1" or a file; the raster covers [x_min, x_max] × [y_min, y_max].
    // Throws videt::Error naming `option` on a bad specification.
    static ExplorationPath parse(const std::string& spec, double x_min_mm, double y_min_mm, double x_max_mm,
                                 double y_max_mm, double raster_spacing_mm, const std::string& option = "path");

    explicit ExplorationPath(std::vector<Vec2> points);  // at least 2 points, not all equal

    double length_mm() const { return cumulative_.back(); }
    // The hand's point after travelling `distance_mm` (there and back along the polyline).
    Vec2 at(double distance_mm) const;
    // Unit direction of travel there.
    Vec2 direction(double distance_mm) const;
    const std::vector<Vec2>& points() const { return points_; }

private:
    double fold(double distance_mm, bool& backward) const;
    int segment_of(double along_mm) const;
    std::vector<Vec2> points_;
    std::vector<double> cumulative_;
};

}  // namespace videt::haptics
