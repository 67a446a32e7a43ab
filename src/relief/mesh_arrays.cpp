#include "mesh_arrays.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "videt/error.hpp"

namespace videt::relief {

Bounds MeshArrays::bounds() const {
    Bounds b;
    if (position.empty()) return b;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    b.min_mm = Vec3::Constant(kInf);
    b.max_mm = Vec3::Constant(-kInf);
    for (std::size_t k = 0; k < position.size(); k += 3) {
        const Vec3 p(position[k], position[k + 1], position[k + 2]);
        b.min_mm = b.min_mm.cwiseMin(p);
        b.max_mm = b.max_mm.cwiseMax(p);
    }
    return b;
}

MeshArrays mesh_arrays(const ReliefModel& model) {
    MeshArrays mesh;
    const int cols = model.columns(), rows = model.rows();
    if (model.empty()) return mesh;
    const std::size_t vertices = static_cast<std::size_t>(model.stats().vertices);
    mesh.position.reserve(3 * vertices);
    mesh.normal.reserve(3 * vertices);
    mesh.uv.reserve(2 * vertices);
    mesh.pixel.reserve(2 * vertices);
    std::vector<std::uint32_t> remap(static_cast<std::size_t>(cols) * rows, 0);
    const int step = model.step_px();
    const double inv_w = 1.0 / model.source_width(), inv_h = 1.0 / model.source_height();
    std::uint32_t next = 0;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            if (!model.vertex_valid(i, j)) continue;
            remap[static_cast<std::size_t>(j) * cols + i] = next++;
            const auto p = vertex_position_f(model, i, j);
            mesh.position.insert(mesh.position.end(), p.begin(), p.end());
            const Vec3 n = model.vertex_normal(i, j);
            mesh.normal.push_back(static_cast<float>(n.x()));
            mesh.normal.push_back(static_cast<float>(n.y()));
            mesh.normal.push_back(static_cast<float>(n.z()));
            const int px = i * step, py = j * step;
            mesh.uv.push_back(static_cast<float>((px + 0.5) * inv_w));
            mesh.uv.push_back(static_cast<float>(1.0 - (py + 0.5) * inv_h));
            mesh.pixel.push_back(px);
            mesh.pixel.push_back(py);
        }
    }
    mesh.index.reserve(3 * static_cast<std::size_t>(model.stats().triangles));
    for (int j = 0; j + 1 < rows; ++j) {
        for (int i = 0; i + 1 < cols; ++i) {
            if (!model.cell_valid(i, j)) continue;
            const std::size_t tl = static_cast<std::size_t>(j) * cols + i, tr = tl + 1, bl = tl + cols, br = bl + 1;
            const std::uint32_t a = remap[tl], b = remap[tr], c = remap[bl], d = remap[br];
            mesh.index.insert(mesh.index.end(), {a, d, b, a, c, d});  // (TL, BR, TR), (TL, BL, BR)
        }
    }
    return mesh;
}

void check_export_input(const std::string& path, const ReliefModel& model, const ImageU8& texture) {
    if (model.empty()) throw Error(path + ": the relief model is empty (no valid disparity)");
    if (texture.empty()) return;
    if (texture.channels() != 1 && texture.channels() != 3)
        throw Error("texture: must have 1 or 3 channels (has " + std::to_string(texture.channels()) + ")");
    const double model_aspect = static_cast<double>(model.source_width()) / model.source_height();
    const double texture_aspect = static_cast<double>(texture.width()) / texture.height();
    if (std::abs(texture_aspect / model_aspect - 1.0) > 0.01)
        throw Error("texture: " + std::to_string(texture.width()) + "x" + std::to_string(texture.height()) +
                    " does not have the aspect ratio of the disparity map (" + std::to_string(model.source_width()) +
                    "x" + std::to_string(model.source_height()) + ")");
}

std::array<std::uint8_t, 3> vertex_colour(const ReliefModel& model, const ImageU8& texture, std::int32_t px,
                                          std::int32_t py, float height_mm) {
    if (texture.empty()) {
        const double range = model.height_curve().height_range_mm();
        const double t = range > 0 ? std::clamp(height_mm / range, 0.0, 1.0) : 0.0;
        const auto g = static_cast<std::uint8_t>(std::lround(60 + 195 * t));
        return {g, g, g};
    }
    const int tx = std::clamp(static_cast<int>((px + 0.5) * texture.width() / model.source_width()), 0, texture.width() - 1);
    const int ty = std::clamp(static_cast<int>((py + 0.5) * texture.height() / model.source_height()), 0, texture.height() - 1);
    if (texture.channels() == 1) {
        const std::uint8_t g = texture(tx, ty);
        return {g, g, g};
    }
    return {texture(tx, ty, 0), texture(tx, ty, 1), texture(tx, ty, 2)};
}

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace videt::relief
