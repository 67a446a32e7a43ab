// Wavefront OBJ + MTL writer: positions (mm), texture coordinates, normals, one material whose
// diffuse map is the texture image written beside the model.
#include <filesystem>

#include "image/atomic_file.hpp"
#include "mesh_arrays.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/export.hpp"

namespace videt::relief {

ExportSummary write_obj(const std::string& path, const ReliefModel& model, const ImageU8& texture) {
    check_export_input(path, model, texture);
    const MeshArrays mesh = mesh_arrays(model);
    ExportSummary summary;
    summary.format = ReliefFormat::obj;
    summary.vertices = static_cast<std::int64_t>(mesh.vertex_count());
    summary.triangles = static_cast<std::int64_t>(mesh.triangle_count());
    summary.bounds = mesh.bounds();
    const bool textured = !texture.empty();
    const std::string mtl_path = std::filesystem::path(path).replace_extension(".mtl").string();
    const std::string texture_file = textured ? texture_path_for(path) : std::string();

    std::string mtl = "# videt bas-relief material\nnewmtl relief\nKa 0.2 0.2 0.2\n";
    mtl += textured ? "Kd 1 1 1\n" : "Kd 0.8 0.8 0.8\n";
    mtl += "Ks 0 0 0\nd 1\nillum 1\n";
    if (textured) mtl += "map_Kd " + file_name(texture_file) + "\n";

    std::string out;
    out.reserve(mesh.vertex_count() * 90 + mesh.triangle_count() * 60 + 256);
    out += "# videt bas-relief model: units mm; x right, y up, z toward the viewer (nearer = higher)\n";
    out += "mtllib " + file_name(mtl_path) + "\no relief\n";
    for (std::size_t k = 0; k < mesh.position.size(); k += 3) {
        out += "v ";
        append_number(out, mesh.position[k]);
        out += ' ';
        append_number(out, mesh.position[k + 1]);
        out += ' ';
        append_number(out, mesh.position[k + 2]);
        out += '\n';
    }
    if (textured) {
        for (std::size_t k = 0; k < mesh.uv.size(); k += 2) {
            out += "vt ";
            append_number(out, mesh.uv[k]);
            out += ' ';
            append_number(out, mesh.uv[k + 1]);
            out += '\n';
        }
    }
    for (std::size_t k = 0; k < mesh.normal.size(); k += 3) {
        out += "vn ";
        append_number(out, mesh.normal[k]);
        out += ' ';
        append_number(out, mesh.normal[k + 1]);
        out += ' ';
        append_number(out, mesh.normal[k + 2]);
        out += '\n';
    }
    out += "usemtl relief\n";
    for (std::size_t k = 0; k < mesh.index.size(); k += 3) {
        out += 'f';
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.index[k + c] + 1;  // OBJ counts from 1
            out += ' ';
            append_number(out, v);
            out += '/';
            if (textured) append_number(out, v);
            out += '/';
            append_number(out, v);
        }
        out += '\n';
    }

    if (textured) {
        write_png(texture_file, texture);
        summary.files.push_back(texture_file);
    }
    AtomicFile mtl_file(mtl_path);
    mtl_file.write(mtl);
    mtl_file.commit();
    summary.files.push_back(mtl_path);
    AtomicFile file(path);
    file.write(out);
    file.commit();
    summary.files.push_back(path);
    return summary;
}

}  // namespace videt::relief
