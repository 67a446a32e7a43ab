// VRML97 writer: one textured IndexedFaceSet, as the paper's Fig. 6 model. Coordinates stay in
// mm inside a Transform that scales them to metres and centres the model; a Viewpoint gives
// the rotated view of Fig. 6 and another the front view.
#include <cstdio>

#include <Eigen/Geometry>

#include "image/atomic_file.hpp"
#include "mesh_arrays.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/export.hpp"
#include "videt/relief/render.hpp"
#include "view.hpp"

namespace videt::relief {
namespace {

std::string viewpoint(const ViewCamera& camera, const Vec3& centre_mm, const char* description) {
    const Eigen::AngleAxisd orientation(camera.rotation);
    const Vec3 position_m = (camera.eye_mm - centre_mm) * 1e-3;
    char text[512];
    std::snprintf(text, sizeof text,
                  "Viewpoint {\n  description \"%s\"\n  position %.6f %.6f %.6f\n  orientation %.6f %.6f %.6f %.6f\n"
                  "  fieldOfView %.6f\n}\n",
                  description, position_m.x(), position_m.y(), position_m.z(), orientation.axis().x(),
                  orientation.axis().y(), orientation.axis().z(), orientation.angle(), camera.fov_rad);
    return text;
}

}  // namespace

ExportSummary write_vrml(const std::string& path, const ReliefModel& model, const ImageU8& texture) {
    check_export_input(path, model, texture);
    const MeshArrays mesh = mesh_arrays(model);
    ExportSummary summary;
    summary.format = ReliefFormat::vrml;
    summary.vertices = static_cast<std::int64_t>(mesh.vertex_count());
    summary.triangles = static_cast<std::int64_t>(mesh.triangle_count());
    summary.bounds = mesh.bounds();
    const Vec3 centre = 0.5 * (summary.bounds.min_mm + summary.bounds.max_mm);

    std::string out;
    out.reserve(mesh.vertex_count() * 80 + mesh.triangle_count() * 30 + 4096);
    out += "#VRML V2.0 utf8\n";
    out += "# videt bas-relief model. Frame: x right, y up, z toward the viewer (nearer = higher).\n";
    out += "# Coordinates in mm, scaled to metres by the Transform below.\n";
    out += "WorldInfo { title \"videt relief\" info [ \"bas-relief model built from a disparity map\" ] }\n";
    out += "NavigationInfo { type [ \"EXAMINE\" \"ANY\" ] headlight TRUE }\n";
    const RenderOptions view;  // the renderer's default rotated view
    out += viewpoint(rotated_view(summary.bounds, view.yaw_deg, view.pitch_deg, view.fov_deg), centre,
                     "rotated view (Fig. 6)");
    out += viewpoint(rotated_view(summary.bounds, 0.0, 0.0, view.fov_deg), centre, "front view");
    char text[256];
    std::snprintf(text, sizeof text, "Transform {\n  translation %.6f %.6f %.6f\n  scale 0.001 0.001 0.001\n",
                  -centre.x() * 1e-3, -centre.y() * 1e-3, -centre.z() * 1e-3);
    out += text;
    out += "  children [\n    Shape {\n      appearance Appearance {\n";
    std::string texture_file;
    if (!texture.empty()) {
        texture_file = texture_path_for(path);
        out += "        material Material { diffuseColor 1 1 1 ambientIntensity 0.3 }\n";
        out += "        texture ImageTexture { url [ \"" + file_name(texture_file) + "\" ] repeatS FALSE repeatT FALSE }\n";
    } else {
        out += "        material Material { diffuseColor 0.8 0.8 0.8 ambientIntensity 0.3 }\n";
    }
    out += "      }\n      geometry IndexedFaceSet {\n        solid FALSE\n        ccw TRUE\n        convex TRUE\n";
    out += "        normalPerVertex TRUE\n        coord Coordinate { point [\n";
    for (std::size_t k = 0; k < mesh.position.size(); k += 3) {
        append_number(out, mesh.position[k]);
        out += ' ';
        append_number(out, mesh.position[k + 1]);
        out += ' ';
        append_number(out, mesh.position[k + 2]);
        out += ",\n";
    }
    out += "        ] }\n        normal Normal { vector [\n";
    for (std::size_t k = 0; k < mesh.normal.size(); k += 3) {
        append_number(out, mesh.normal[k]);
        out += ' ';
        append_number(out, mesh.normal[k + 1]);
        out += ' ';
        append_number(out, mesh.normal[k + 2]);
        out += ",\n";
    }
    out += "        ] }\n";
    if (!texture.empty()) {
        out += "        texCoord TextureCoordinate { point [\n";
        for (std::size_t k = 0; k < mesh.uv.size(); k += 2) {
            append_number(out, mesh.uv[k]);
            out += ' ';
            append_number(out, mesh.uv[k + 1]);
            out += ",\n";
        }
        out += "        ] }\n";
    }
    out += "        coordIndex [\n";
    for (std::size_t k = 0; k < mesh.index.size(); k += 3) {
        append_number(out, mesh.index[k]);
        out += ' ';
        append_number(out, mesh.index[k + 1]);
        out += ' ';
        append_number(out, mesh.index[k + 2]);
        out += " -1,\n";
    }
    out += "        ]\n      }\n    }\n  ]\n}\n";

    if (!texture.empty()) {
        write_png(texture_file, texture);
        summary.files.push_back(texture_file);
    }
    AtomicFile file(path);
    file.write(out);
    file.commit();
    summary.files.push_back(path);
    return summary;
}

}  // namespace videt::relief
