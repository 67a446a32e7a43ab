#pragma once
// Writing a relief model to files that other tools read. Coordinates are the model's, in mm
// (glTF and VRML wrap them in a 0.001 scale so that those files are in metres, as their specs
// say). The texture, when given, is the left image the disparity belongs to (any size with the
// disparity map's aspect ratio), projected onto the relief: vertex (i, j) gets the texture
// point of its source pixel (i·step, j·step).
//   .wrl  VRML97: IndexedFaceSet + ImageTexture + TextureCoordinate; texture as <stem>_texture.png
//   .glb  glTF 2.0 binary, texture embedded
//   .ply  binary PLY, vertex normals and colours (texture colour, or gray by height)
//   .obj  OBJ + <stem>.mtl, texture as <stem>_texture.png
//   .stl  binary STL, a closed solid: relief on top, flat base `base_mm` thick under z = 0,
//         four side walls; dropped cells are closed at z = 0 there (the floor of the relief)
// Every file is written to a temporary name and renamed (texture first, model last), so a
// failure leaves no partial file. Bad input throws videt::Error naming the file or option.
#include <string>
#include <vector>

#include "videt/image.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::relief {

enum class ReliefFormat { vrml, gltf, ply, obj, stl };

const char* to_string(ReliefFormat format);  // "wrl", "glb", "ply", "obj", "stl"
// By the extension of `path` (case-insensitive); throws videt::Error naming the path otherwise.
ReliefFormat format_from_path(const std::string& path);

struct ExportOptions {
    double base_mm = 3.0;  // STL base thickness, > 0 (option --base-mm)
};

// What was written: the geometry in the file (for STL including base and walls).
struct ExportSummary {
    ReliefFormat format = ReliefFormat::stl;
    std::vector<std::string> files;  // the model file last
    std::int64_t vertices = 0;
    std::int64_t triangles = 0;
    Bounds bounds;  // mm, model frame
};

// Writes `model` to `path` in the format its extension names. `texture` may be empty (none).
// Throws videt::Error for an empty model, a bad extension, a texture whose aspect ratio does
// not match, or an I/O failure.
ExportSummary write_relief(const std::string& path, const ReliefModel& model, const ImageU8& texture = {},
                           const ExportOptions& options = {});

ExportSummary write_vrml(const std::string& path, const ReliefModel& model, const ImageU8& texture = {});
ExportSummary write_gltf(const std::string& path, const ReliefModel& model, const ImageU8& texture = {});
ExportSummary write_ply(const std::string& path, const ReliefModel& model, const ImageU8& texture = {});
ExportSummary write_obj(const std::string& path, const ReliefModel& model, const ImageU8& texture = {});
ExportSummary write_stl(const std::string& path, const ReliefModel& model, const ExportOptions& options = {});

// Path of the texture image written beside a .wrl or .obj: <dir>/<stem>_texture.png.
std::string texture_path_for(const std::string& model_path);

// Every file write_relief writes for `path`, in its order (the model last): the texture of a
// textured .wrl or .obj, an .obj's <stem>.mtl, the model. Throws like format_from_path.
std::vector<std::string> relief_files(const std::string& path, bool textured);

}  // namespace videt::relief
