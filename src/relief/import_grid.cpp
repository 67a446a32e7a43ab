#include "import_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/checked.hpp"
#include "videt/error.hpp"

namespace videt::relief {
namespace {

// The grid the vertices lie on: spacing s (mm) and size, each checked before it is used.
struct Grid {
    double s = 0.0;
    std::int64_t cols = 0, rows = 0;
};

Grid fit_grid(const std::string& path, const std::string& format, const GridVertices& v) {
    // Spacing: the smallest gap between distinct x (or y) values.
    auto smallest_gap = [](std::vector<float> values) {
        std::sort(values.begin(), values.end());
        double gap = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < values.size(); ++k)
            if (values[k] - values[k - 1] > 1e-4) gap = std::min(gap, static_cast<double>(values[k] - values[k - 1]));
        return gap;
    };
    const double gap = std::min(smallest_gap(v.x), smallest_gap(v.y));
    if (!std::isfinite(gap) || !(gap > 0.0)) throw Error(path + ": " + format + " vertices do not form a relief grid");
    const double max_x = *std::max_element(v.x.begin(), v.x.end()), max_y = *std::max_element(v.y.begin(), v.y.end());
    std::int64_t cells_x = 0, cells_y = 0;  // in range before anything is converted to an integer
    if (!detail::rounded_within(max_x / gap, -kMaxImageSide, kMaxImageSide, cells_x) ||
        !detail::rounded_within(max_y / gap, -kMaxImageSide, kMaxImageSide, cells_y))
        throw Error(path + ": " + format + " vertices span more than " + std::to_string(kMaxImageSide) +
                    " grid cells a side (spacing " + std::to_string(gap) + " mm)");
    Grid g;
    // Refined over the whole width (a float gap alone drifts by a fraction of a cell across it).
    g.s = max_x > gap ? max_x / static_cast<double>(cells_x) : gap;
    if (!detail::rounded_within(max_x / g.s, 0, kMaxImageSide - 1, g.cols) ||
        !detail::rounded_within(max_y / g.s, 0, kMaxImageSide - 1, g.rows))
        throw Error(path + ": " + format + " vertices do not form a relief grid");
    ++g.cols;
    ++g.rows;
    if (g.cols < 2 || g.rows < 2) throw Error(path + ": " + format + " vertices do not form a relief grid");
    if (g.cols * g.rows > kMaxReliefGridPoints)
        throw Error(path + ": " + format + " vertices span a " + std::to_string(g.cols) + "x" + std::to_string(g.rows) +
                    " grid, more than the limit of " + std::to_string(kMaxReliefGridPoints) + " points");
    return g;
}

}  // namespace

ReliefModel relief_from_grid_vertices(const std::string& path, const char* format, const GridVertices& v) {
    const std::string name(format);
    if (v.x.empty()) throw Error(path + ": " + name + " without vertices");
    for (std::size_t k = 0; k < v.x.size(); ++k)
        if (!std::isfinite(v.x[k]) || !std::isfinite(v.y[k]) || !std::isfinite(v.z[k]) || v.x[k] < -1e-3f || v.y[k] < -1e-3f)
            throw Error(path + ": " + name + " vertex " + std::to_string(k) + " is not a relief grid point");
    const Grid g = fit_grid(path, name, v);
    ImageF32 heights(static_cast<int>(g.cols), static_cast<int>(g.rows), 1, std::numeric_limits<float>::infinity());
    float top = 0.0f;
    for (std::size_t k = 0; k < v.x.size(); ++k) {
        const double fi = v.x[k] / g.s, fj = v.y[k] / g.s;
        const long long i = std::llround(fi), j = std::llround(fj);  // |fi|, |fj| <= the grid's side + 1
        if (std::abs(fi - i) > 0.01 || std::abs(fj - j) > 0.01 || i < 0 || j < 0 || i >= g.cols || j >= g.rows)
            throw Error(path + ": " + name + " vertex " + std::to_string(k) + " is off the relief grid");
        heights(static_cast<int>(i), static_cast<int>(g.rows - 1 - j)) = std::max(v.z[k], 0.0f);
        top = std::max(top, v.z[k]);
    }
    ReliefParams p;
    p.step_px = 1;
    p.width_mm = g.s * static_cast<double>(g.cols - 1);
    p.height_mm = top > 0.0f ? top : 1.0;
    p.mapping.kind = HeightMapKind::linear;
    p.mapping.fixed_range = true;
    p.mapping.disparity_min_px = 0.0;
    p.mapping.disparity_max_px = p.height_mm;  // height = disparity: the identity
    p.invalid = InvalidSamples::drop_cells;
    return ReliefModel::build(heights, p);
}

}  // namespace videt::relief
