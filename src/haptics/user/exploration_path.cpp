// Exploration paths: raster, line, polyline file; there-and-back traversal by arc length.
#include "videt/haptics/user/exploration_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "videt/error.hpp"

namespace videt::haptics {

ExplorationPath::ExplorationPath(std::vector<Vec2> points) : points_(std::move(points)) {
    if (points_.size() < 2) throw Error("exploration path: needs at least 2 points");
    cumulative_.resize(points_.size());
    cumulative_[0] = 0.0;
    for (std::size_t k = 1; k < points_.size(); ++k) {
        if (!points_[k].allFinite()) throw Error("exploration path: point " + std::to_string(k + 1) + " is not finite");
        cumulative_[k] = cumulative_[k - 1] + (points_[k] - points_[k - 1]).norm();
    }
    if (!points_[0].allFinite()) throw Error("exploration path: point 1 is not finite");
    if (!(cumulative_.back() > 1e-6)) throw Error("exploration path: has zero length");
}

ExplorationPath ExplorationPath::raster(double x_min, double y_min, double x_max, double y_max, double spacing) {
    if (!(x_max > x_min && y_max >= y_min) || !(spacing > 0.0))
        throw Error("raster path: empty area or spacing not > 0");
    std::vector<Vec2> pts;
    const int lines = static_cast<int>(std::floor((y_max - y_min) / spacing + 1e-9)) + 1;
    for (int k = 0; k < lines; ++k) {
        const double y = y_max - k * spacing;
        const bool rightward = (k % 2) == 0;
        pts.emplace_back(rightward ? x_min : x_max, y);
        pts.emplace_back(rightward ? x_max : x_min, y);
    }
    return ExplorationPath(std::move(pts));
}

ExplorationPath ExplorationPath::line(const Vec2& from_mm, const Vec2& to_mm) {
    return ExplorationPath(std::vector<Vec2>{from_mm, to_mm});
}

ExplorationPath ExplorationPath::from_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open path file");
    std::vector<Vec2> pts;
    std::string text;
    int line_no = 0;
    while (std::getline(in, text)) {
        ++line_no;
        std::replace(text.begin(), text.end(), ',', ' ');
        std::istringstream fields(text);
        std::string first;
        if (!(fields >> first) || first[0] == '#') continue;
        double x = 0.0, y = 0.0;
        std::string rest;
        std::istringstream fx(first);
        if (!(fx >> x) || !(fx >> std::ws).eof() || !(fields >> y) || (fields >> rest) || !std::isfinite(x) ||
            !std::isfinite(y))
            throw Error(path + ":" + std::to_string(line_no) + ": expected two numbers 'x y' in mm");
        pts.emplace_back(x, y);
    }
    if (pts.size() < 2) throw Error(path + ": a path file needs at least 2 points");
    try {
        return ExplorationPath(std::move(pts));
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
}

ExplorationPath ExplorationPath::parse(const std::string& spec, double x_min, double y_min, double x_max, double y_max,
                                       double raster_spacing_mm, const std::string& option) {
    if (spec == "raster") return raster(x_min, y_min, x_max, y_max, raster_spacing_mm);
    if (spec.rfind("line:", 0) == 0) {
        double v[4];
        char extra = 0;
        if (std::sscanf(spec.c_str() + 5, "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &extra) != 4)
            throw ParameterError(option, "expected line:X0,Y0,X1,Y1 in mm (got '" + spec + "')");
        try {
            return line(Vec2(v[0], v[1]), Vec2(v[2], v[3]));
        } catch (const Error& e) {
            throw ParameterError(option, e.what());
        }
    }
    std::ifstream probe(spec);
    if (!probe) throw ParameterError(option, "'" + spec + "' is neither raster, line:X0,Y0,X1,Y1 nor a readable path file");
    return from_file(spec);
}

double ExplorationPath::fold(double distance_mm, bool& backward) const {
    const double len = length_mm();
    double d = std::fmod(std::max(distance_mm, 0.0), 2.0 * len);
    backward = d > len;
    return backward ? 2.0 * len - d : d;
}

int ExplorationPath::segment_of(double along) const {
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), along);
    const int k = static_cast<int>(it - cumulative_.begin()) - 1;
    return std::clamp(k, 0, static_cast<int>(points_.size()) - 2);
}

Vec2 ExplorationPath::at(double distance_mm) const {
    bool backward = false;
    const double along = fold(distance_mm, backward);
    int k = segment_of(along);
    // Skip zero-length segments (repeated points).
    const double seg = cumulative_[k + 1] - cumulative_[k];
    if (seg <= 0.0) return points_[k + 1];
    const double t = std::clamp((along - cumulative_[k]) / seg, 0.0, 1.0);
    return points_[k] + t * (points_[k + 1] - points_[k]);
}

Vec2 ExplorationPath::direction(double distance_mm) const {
    bool backward = false;
    const double along = fold(distance_mm, backward);
    int k = segment_of(along);
    Vec2 d = points_[k + 1] - points_[k];
    const double n = d.norm();
    if (n <= 0.0) return Vec2::UnitX();
    d /= n;
    return backward ? Vec2(-d) : d;
}

}  // namespace videt::haptics
