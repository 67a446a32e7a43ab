#pragma once
// MeshArrays: the valid part of a relief model as flat vertex and index arrays (the shape every
// exporter and the renderer consume), plus small helpers the exporters share.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "videt/image.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct MeshArrays {
    std::vector<float> position;        // 3 per vertex, mm, model frame
    std::vector<float> normal;          // 3 per vertex, unit
    std::vector<float> uv;              // 2 per vertex: u to the right, v up (0 = image bottom)
    std::vector<std::int32_t> pixel;    // 2 per vertex: source pixel (x, y) of the vertex
    std::vector<std::uint32_t> index;   // 3 per triangle, counter-clockwise seen from +z
    std::size_t vertex_count() const { return position.size() / 3; }
    std::size_t triangle_count() const { return index.size() / 3; }
    Bounds bounds() const;
};

// Vertices used by valid triangles, in grid order, and the valid triangles.
MeshArrays mesh_arrays(const ReliefModel& model);

// Position of grid vertex (i, j) as the floats every writer stores (identical for shared
// vertices); an invalid vertex (NaN height) is put at z = 0, the relief's floor.
inline std::array<float, 3> vertex_position_f(const ReliefModel& model, int i, int j) {
    const double z = model.vertex_height_mm(i, j);
    return {static_cast<float>(i * model.spacing_mm()), static_cast<float>((model.rows() - 1 - j) * model.spacing_mm()),
            std::isnan(z) ? 0.0f : static_cast<float>(z)};
}

// Throws videt::Error (naming `path`) for an empty model, and for a texture that is not 1- or
// 3-channel or whose aspect ratio differs from the disparity map's by more than 1 %.
void check_export_input(const std::string& path, const ReliefModel& model, const ImageU8& texture);

// RGB colour of a vertex: the texture at its source pixel, or gray by height without texture.
std::array<std::uint8_t, 3> vertex_colour(const ReliefModel& model, const ImageU8& texture, std::int32_t px,
                                          std::int32_t py, float height_mm);

// Shortest text that reads back as the same float (std::to_chars), appended.
inline void append_number(std::string& out, float v) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}
inline void append_number(std::string& out, std::uint32_t v) {
    char buffer[16];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, result.ptr);
}

// File name part of a path ("dir/a.png" → "a.png").
std::string file_name(const std::string& path);

}  // namespace videt::relief
