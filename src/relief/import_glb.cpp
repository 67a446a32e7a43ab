// Reading back a relief model saved as glTF 2.0 binary (.glb) by this project's writer
// (export_gltf.cpp): the POSITION accessor of the first mesh's first primitive, float VEC3 in mm,
// under a first node that scales mm to m (0.001), as write_gltf makes it. Only those bytes of
// the binary chunk are read; normals, texture coordinates, indices and texture are ignored.
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/checked.hpp"
#include "core/input_file.hpp"
#include "import_grid.hpp"
#include "videt/error.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {
namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67u, kJsonChunk = 0x4E4F534Au, kBinChunk = 0x004E4942u;
constexpr std::uint32_t kFloat = 5126;

std::uint32_t le32(const unsigned char* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

// A non-negative integer member of a glTF object, `fallback` when absent; at most `limit`.
std::int64_t member(const nlohmann::json& object, const char* name, std::int64_t fallback, std::int64_t limit) {
    if (!object.contains(name)) {
        if (fallback < 0) throw Error(std::string("no ") + name);
        return fallback;
    }
    const nlohmann::json& v = object.at(name);
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > static_cast<std::uint64_t>(limit))
        throw Error(std::string(name) + " is not an integer from 0 to " + std::to_string(limit));
    return static_cast<std::int64_t>(v.get<std::uint64_t>());
}

// Where the positions are: bytes from the start of the binary chunk, and their count.
struct PositionSpan {
    std::int64_t offset = 0, count = 0;
};

// The positions' span within a binary chunk of `bin_bytes`, from the JSON chunk; throws
// videt::Error (its message without the path) or nlohmann::json::exception.
PositionSpan find_positions(const nlohmann::json& doc, std::int64_t bin_bytes) {
    const nlohmann::json& node = doc.at("nodes").at(0);
    const nlohmann::json& scale = node.at("scale");
    if (member(node, "mesh", -1, 0) != 0 || !scale.is_array() || scale.size() != 3 || scale[0] != 0.001 ||
        scale[1] != 0.001 || scale[2] != 0.001)
        throw Error("its first node does not scale the relief's mm to m (0.001) as videt relief writes it");
    const nlohmann::json& primitive = doc.at("meshes").at(0).at("primitives").at(0);
    const nlohmann::json& accessors = doc.at("accessors");
    const std::int64_t index = member(primitive.at("attributes"), "POSITION", -1, std::numeric_limits<std::int32_t>::max());
    const nlohmann::json& accessor = accessors.at(static_cast<std::size_t>(index));
    if (member(accessor, "componentType", -1, 1 << 16) != kFloat || accessor.at("type") != "VEC3")
        throw Error("its positions are not float VEC3");
    PositionSpan span;
    span.count = member(accessor, "count", -1, kMaxReliefVertices);
    const nlohmann::json& view = doc.at("bufferViews").at(static_cast<std::size_t>(member(accessor, "bufferView", -1, 1 << 30)));
    if (member(view, "buffer", 0, 0) != 0 || member(view, "byteStride", 12, 255) != 12)
        throw Error("its positions are not packed in the binary chunk");
    const std::int64_t view_offset = member(view, "byteOffset", 0, bin_bytes);
    const std::int64_t view_length = member(view, "byteLength", -1, bin_bytes);
    const std::int64_t accessor_offset = member(accessor, "byteOffset", 0, bin_bytes);
    if (!detail::span_fits(view_offset, view_length, bin_bytes) ||
        !detail::span_fits(accessor_offset, 12 * span.count, view_length))
        throw Error("its positions lie outside the binary chunk");
    span.offset = view_offset + accessor_offset;
    return span;
}

}  // namespace

ReliefModel read_glb_relief(const std::string& path) {
    const std::int64_t file_bytes =
        detail::input_file_size(path, std::numeric_limits<std::uint32_t>::max(), "glTF binary file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    unsigned char header[20];
    in.read(reinterpret_cast<char*>(header), sizeof header);
    if (in.gcount() != sizeof header || le32(header) != kGlbMagic)
        throw Error(path + ": not a glTF binary file (no 'glTF' header)");
    if (le32(header + 4) != 2) throw Error(path + ": glTF binary version " + std::to_string(le32(header + 4)) + " (2 is read)");
    if (le32(header + 8) > file_bytes) throw Error(path + ": truncated glTF binary file (its header declares " +
                                                  std::to_string(le32(header + 8)) + " bytes)");
    const std::int64_t json_bytes = le32(header + 12);
    if (le32(header + 16) != kJsonChunk || !detail::span_fits(20, json_bytes + 8, file_bytes))
        throw Error(path + ": corrupt glTF binary file (no JSON chunk that fits in the file)");
    std::string text(static_cast<std::size_t>(json_bytes), '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    unsigned char bin_header[8];
    in.read(reinterpret_cast<char*>(bin_header), sizeof bin_header);
    const std::int64_t bin_start = 20 + json_bytes + 8, bin_bytes = le32(bin_header);
    if (!in || le32(bin_header + 4) != kBinChunk || !detail::span_fits(bin_start, bin_bytes, file_bytes))
        throw Error(path + ": corrupt glTF binary file (no binary chunk that fits in the file)");
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded()) throw Error(path + ": corrupt glTF binary file (its JSON chunk does not parse)");
    PositionSpan span;
    try {
        span = find_positions(doc, bin_bytes);
    } catch (const nlohmann::json::exception&) {
        throw Error(path + ": not a relief model written by videt relief (no mesh positions where it writes them)");
    } catch (const Error& e) {
        throw Error(path + ": not a relief model written by videt relief: " + e.what());
    }
    const auto n = static_cast<std::size_t>(span.count);
    std::vector<float> xyz(3 * n);
    in.seekg(bin_start + span.offset);
    in.read(reinterpret_cast<char*>(xyz.data()), static_cast<std::streamsize>(xyz.size() * sizeof(float)));
    if (in.gcount() != static_cast<std::streamsize>(xyz.size() * sizeof(float))) throw Error(path + ": truncated glTF positions");
    GridVertices v{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
    for (std::size_t k = 0; k < n; ++k) {
        v.x[k] = xyz[3 * k];
        v.y[k] = xyz[3 * k + 1];
        v.z[k] = xyz[3 * k + 2];
    }
    return relief_from_grid_vertices(path, "glTF", v);
}

}  // namespace videt::relief
