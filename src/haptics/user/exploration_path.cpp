// Exploration paths: row, raster, line, polyline file (the grammar: parse); there-and-back traversal by arc length.
#include "videt/haptics/user/exploration_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/input_file.hpp"
#include "videt/error.hpp"

namespace videt::haptics {
namespace {

std::string mm_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

ExplorationPath::ExplorationPath(std::vector<Vec2> points) : points_(std::move(points)) {
    if (points_.size() < 2) throw Error("exploration path: needs at least 2 points");
    if (static_cast<std::int64_t>(points_.size()) > kMaxPathPoints)
        throw Error("exploration path: " + std::to_string(points_.size()) + " points, more than the limit of " +
                    std::to_string(kMaxPathPoints));
    cumulative_.resize(points_.size());
    cumulative_[0] = 0.0;
    for (std::size_t k = 1; k < points_.size(); ++k) {
        if (!points_[k].allFinite()) throw Error("exploration path: point " + std::to_string(k + 1) + " is not finite");
        cumulative_[k] = cumulative_[k - 1] + (points_[k] - points_[k - 1]).norm();
    }
    if (!points_[0].allFinite()) throw Error("exploration path: point 1 is not finite");
    if (!std::isfinite(cumulative_.back())) throw Error("exploration path: its length is not a finite number of mm");
    if (!(cumulative_.back() > 1e-6)) throw Error("exploration path: has zero length");
}

ExplorationPath ExplorationPath::raster(double x_min, double y_min, double x_max, double y_max, double spacing) {
    if (!(x_max > x_min && y_max >= y_min)) throw Error("raster path: empty area");
    const std::string name = "ExplorationPath::raster_spacing_mm";
    if (!(spacing >= kMinRasterSpacingMm) || !std::isfinite(spacing))
        throw ParameterError(name, "must be at least " + mm_text(kMinRasterSpacingMm) + " mm (a fingertip feels nothing finer)");
    // The line count in floating point first: its conversion to an integer must not overflow.
    const double lines_wanted = std::floor((y_max - y_min) / spacing + 1e-9) + 1.0;
    if (!(2.0 * lines_wanted <= static_cast<double>(kMaxPathPoints)))
        throw ParameterError(name, "a raster of lines " + mm_text(spacing) + " mm apart over " + mm_text(y_max - y_min) +
                                       " mm needs more than " + std::to_string(kMaxPathPoints) + " points");
    std::vector<Vec2> pts;
    const int lines = static_cast<int>(lines_wanted);
    pts.reserve(2 * static_cast<std::size_t>(lines));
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
    detail::input_file_size(path, kMaxPathFileBytes, "path file");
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
        if (static_cast<std::int64_t>(pts.size()) == kMaxPathPoints)
            throw Error(path + ":" + std::to_string(line_no) + ": more than " + std::to_string(kMaxPathPoints) +
                        " points (the limit of a path)");
        pts.emplace_back(x, y);
    }
    if (pts.size() < 2) throw Error(path + ": a path file needs at least 2 points");
    try {
        return ExplorationPath(std::move(pts));
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
}

bool ExplorationPath::names_file(const std::string& spec) {
    return spec != "raster" && spec.rfind("row:", 0) != 0 && spec.rfind("line:", 0) != 0;
}

ExplorationPath ExplorationPath::parse(const std::string& spec, const PathArea& area, const std::string& option) {
    const double m = area.margin_mm, ex = area.extent_x_mm, ey = area.extent_y_mm;
    if (spec.rfind("row:", 0) == 0) {
        const std::string fraction = spec.substr(4);
        std::size_t used = 0;
        double f = -1.0;
        try {
            f = std::stod(fraction, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != fraction.size() || !(f >= 0.0 && f <= 1.0))
            throw ParameterError(option, spec + ": expected row:F with F in [0, 1]");
        const double y = ey * (1.0 - f);
        return line({m, y}, {ex - m, y});
    }
    if (spec == "raster") return raster(m, m, ex - m, ey - m, area.raster_spacing_mm);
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
    if (!detail::readable(spec)) throw ParameterError(option, "'" + spec + "' is neither raster, line:X0,Y0,X1,Y1 nor a readable path file");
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

Vec2 ExplorationPath::point_on(int k, double along) const {
    // Skip zero-length segments (repeated points).
    const double seg = cumulative_[k + 1] - cumulative_[k];
    if (seg <= 0.0) return points_[k + 1];
    const double t = std::clamp((along - cumulative_[k]) / seg, 0.0, 1.0);
    return points_[k] + t * (points_[k + 1] - points_[k]);
}

Vec2 ExplorationPath::at(double distance_mm) const {
    bool backward = false;
    const double along = fold(distance_mm, backward);
    return point_on(segment_of(along), along);
}

void ExplorationPath::for_each_sample(double step_mm, std::int64_t max_samples,
                                      const std::function<void(const Vec2&)>& visit) const {
    const double len = length_mm();
    const bool capped = !(len / step_mm + 1.0 <= static_cast<double>(max_samples));
    const std::int64_t n = capped ? max_samples : std::max<std::int64_t>(2, static_cast<std::int64_t>(len / step_mm) + 1);
    const int last = static_cast<int>(points_.size()) - 2;
    int k = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        bool backward = false;
        const double along = fold(len * static_cast<double>(i) / static_cast<double>(n - 1), backward);
        if (along < cumulative_[k]) k = segment_of(along);  // never, the distances only grow; but exact if so
        while (k < last && cumulative_[k + 1] <= along) ++k;  // as segment_of's binary search finds it
        visit(point_on(k, along));
    }
    if (capped)
        for (const Vec2& p : points_) visit(p);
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
