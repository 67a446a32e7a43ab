// Choosing the exporter by file extension.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include "videt/error.hpp"
#include "videt/relief/export.hpp"

namespace videt::relief {

const char* to_string(ReliefFormat format) {
    switch (format) {
        case ReliefFormat::vrml: return "wrl";
        case ReliefFormat::gltf: return "glb";
        case ReliefFormat::ply: return "ply";
        case ReliefFormat::obj: return "obj";
        case ReliefFormat::stl: return "stl";
    }
    return "stl";
}

ReliefFormat format_from_path(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".wrl") return ReliefFormat::vrml;
    if (ext == ".glb") return ReliefFormat::gltf;
    if (ext == ".ply") return ReliefFormat::ply;
    if (ext == ".obj") return ReliefFormat::obj;
    if (ext == ".stl") return ReliefFormat::stl;
    throw Error(path + ": unknown model format '" + ext + "' (expected .wrl, .glb, .ply, .obj or .stl)");
}

std::string texture_path_for(const std::string& model_path) {
    std::filesystem::path p(model_path);
    p.replace_filename(p.stem().string() + "_texture.png");
    return p.string();
}

std::vector<std::string> relief_files(const std::string& path, bool textured) {
    const ReliefFormat format = format_from_path(path);
    std::vector<std::string> files;
    if (textured && (format == ReliefFormat::vrml || format == ReliefFormat::obj)) files.push_back(texture_path_for(path));
    if (format == ReliefFormat::obj) files.push_back(std::filesystem::path(path).replace_extension(".mtl").string());
    files.push_back(path);
    return files;
}

ExportSummary write_relief(const std::string& path, const ReliefModel& model, const ImageU8& texture,
                           const ExportOptions& options) {
    switch (format_from_path(path)) {
        case ReliefFormat::vrml: return write_vrml(path, model, texture);
        case ReliefFormat::gltf: return write_gltf(path, model, texture);
        case ReliefFormat::ply: return write_ply(path, model, texture);
        case ReliefFormat::obj: return write_obj(path, model, texture);
        case ReliefFormat::stl: return write_stl(path, model, options);
    }
    throw Error(path + ": unknown model format");
}

}  // namespace videt::relief
