// Binary PLY writer (little endian): vertex position (mm), normal and RGB colour; triangles as
// lists of 3 int indices.
#include <cstring>

#include "image/atomic_file.hpp"
#include "mesh_arrays.hpp"
#include "videt/relief/export.hpp"

namespace videt::relief {

ExportSummary write_ply(const std::string& path, const ReliefModel& model, const ImageU8& texture) {
    check_export_input(path, model, texture);
    const MeshArrays mesh = mesh_arrays(model);
    ExportSummary summary;
    summary.format = ReliefFormat::ply;
    summary.vertices = static_cast<std::int64_t>(mesh.vertex_count());
    summary.triangles = static_cast<std::int64_t>(mesh.triangle_count());
    summary.bounds = mesh.bounds();

    std::string header = "ply\nformat binary_little_endian 1.0\n";
    header += "comment videt bas-relief model: units mm; x right, y up, z toward the viewer (nearer = higher)\n";
    header += "comment vertex colours: " + std::string(texture.empty() ? "gray by height" : "texture (left image)") + "\n";
    header += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
    header += "property float x\nproperty float y\nproperty float z\n";
    header += "property float nx\nproperty float ny\nproperty float nz\n";
    header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    header += "element face " + std::to_string(mesh.triangle_count()) + "\n";
    header += "property list uchar int vertex_indices\nend_header\n";

    constexpr std::size_t kVertexBytes = 6 * 4 + 3, kFaceBytes = 1 + 3 * 4;
    std::vector<std::uint8_t> body(mesh.vertex_count() * kVertexBytes + mesh.triangle_count() * kFaceBytes);
    std::uint8_t* out = body.data();
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        std::memcpy(out, &mesh.position[3 * v], 12);
        std::memcpy(out + 12, &mesh.normal[3 * v], 12);
        const auto rgb = vertex_colour(model, texture, mesh.pixel[2 * v], mesh.pixel[2 * v + 1], mesh.position[3 * v + 2]);
        std::memcpy(out + 24, rgb.data(), 3);
        out += kVertexBytes;
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
        *out = 3;
        for (int k = 0; k < 3; ++k) {
            const auto index = static_cast<std::int32_t>(mesh.index[3 * t + k]);
            std::memcpy(out + 1 + 4 * k, &index, 4);
        }
        out += kFaceBytes;
    }
    AtomicFile file(path);
    file.write(header);
    file.write(body.data(), body.size());
    file.commit();
    summary.files.push_back(path);
    return summary;
}

}  // namespace videt::relief
