// Binary STL writer: the relief as a closed, consistently oriented solid for 3D printing a
// tactile model. Top: the whole grid (two triangles per cell; dropped cells and invalid
// vertices at z = 0, the relief's floor). Sides: a vertical wall under every boundary edge down
// to z = −base_mm. Bottom: a fan from the centre of the base to every boundary edge, so every
// edge of the solid is shared by exactly two facets. Facet normals point outward.
#include <cmath>
#include <cstring>

#include "image/atomic_file.hpp"
#include "mesh_arrays.hpp"
#include "videt/error.hpp"
#include "videt/relief/export.hpp"

namespace videt::relief {
namespace {

using Point = std::array<float, 3>;

class StlFacets {
public:
    explicit StlFacets(std::size_t count) { bytes_.reserve(84 + count * 50); bytes_.resize(84, 0); }
    void add(const Point& a, const Point& b, const Point& c) {
        const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
        const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
        double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        if (len > 0) nx /= len, ny /= len, nz /= len;
        const float n[3] = {static_cast<float>(nx), static_cast<float>(ny), static_cast<float>(nz)};
        put(n, 12);
        put(a.data(), 12);
        put(b.data(), 12);
        put(c.data(), 12);
        const std::uint16_t attributes = 0;
        put(&attributes, 2);
        ++count_;
    }
    std::vector<std::uint8_t>& finish() {
        const char title[] = "videt bas-relief, binary STL, units mm, z up = toward the viewer";
        std::memcpy(bytes_.data(), title, sizeof title - 1);
        std::memcpy(bytes_.data() + 80, &count_, 4);
        return bytes_;
    }
    std::uint32_t count() const { return count_; }

private:
    void put(const void* data, std::size_t n) {
        const auto* p = static_cast<const std::uint8_t*>(data);
        bytes_.insert(bytes_.end(), p, p + n);
    }
    std::vector<std::uint8_t> bytes_;
    std::uint32_t count_ = 0;
};

}  // namespace

ExportSummary write_stl(const std::string& path, const ReliefModel& model, const ExportOptions& options) {
    if (!(options.base_mm > 0.0) || !std::isfinite(options.base_mm))
        throw ParameterError("ExportOptions::base_mm", "the STL base must be a positive thickness in mm (got " +
                                                           std::to_string(options.base_mm) + ")");
    check_export_input(path, model, {});
    const int cols = model.columns(), rows = model.rows();
    const int cx = cols - 1, cy = rows - 1;
    const std::size_t perimeter = 2 * static_cast<std::size_t>(cx + cy);
    StlFacets facets(2 * static_cast<std::size_t>(cx) * cy + 3 * perimeter);

    std::vector<Point> top(static_cast<std::size_t>(cols) * rows);
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i) top[static_cast<std::size_t>(j) * cols + i] = vertex_position_f(model, i, j);
    for (int j = 0; j < cy; ++j) {
        for (int i = 0; i < cx; ++i) {
            const std::size_t tl = static_cast<std::size_t>(j) * cols + i, tr = tl + 1, bl = tl + cols, br = bl + 1;
            facets.add(top[tl], top[br], top[tr]);
            facets.add(top[tl], top[bl], top[br]);
        }
    }
    // Boundary loop, counter-clockwise seen from +z: bottom row left to right, right column
    // upward, top row right to left, left column downward.
    std::vector<std::size_t> loop;
    loop.reserve(perimeter + 1);
    for (int i = 0; i < cx; ++i) loop.push_back(static_cast<std::size_t>(cy) * cols + i);
    for (int j = cy; j > 0; --j) loop.push_back(static_cast<std::size_t>(j) * cols + cx);
    for (int i = cx; i > 0; --i) loop.push_back(static_cast<std::size_t>(i));
    for (int j = 0; j < cy; ++j) loop.push_back(static_cast<std::size_t>(j) * cols);
    loop.push_back(loop.front());
    const auto base_z = static_cast<float>(-options.base_mm);
    const Point centre = {static_cast<float>(0.5 * model.extent_x_mm()), static_cast<float>(0.5 * model.extent_y_mm()),
                          base_z};
    for (std::size_t k = 0; k < perimeter; ++k) {
        const Point& a_top = top[loop[k]];
        const Point& b_top = top[loop[k + 1]];
        const Point a_bottom = {a_top[0], a_top[1], base_z};
        const Point b_bottom = {b_top[0], b_top[1], base_z};
        facets.add(b_top, a_top, a_bottom);
        facets.add(b_top, a_bottom, b_bottom);
        facets.add(b_bottom, a_bottom, centre);
    }

    ExportSummary summary;
    summary.format = ReliefFormat::stl;
    summary.vertices = static_cast<std::int64_t>(top.size() + perimeter + 1);
    summary.triangles = facets.count();
    Bounds& b = summary.bounds;
    b.min_mm = Vec3(0.0, 0.0, base_z);
    b.max_mm = Vec3(top[static_cast<std::size_t>(cx)][0], top[0][1], -1e300);
    for (const Point& p : top) b.max_mm.z() = std::max(b.max_mm.z(), static_cast<double>(p[2]));
    AtomicFile file(path);
    const auto& bytes = facets.finish();
    file.write(bytes.data(), bytes.size());
    file.commit();
    summary.files.push_back(path);
    return summary;
}

}  // namespace videt::relief
