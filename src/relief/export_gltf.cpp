// glTF 2.0 binary (.glb) writer: one mesh primitive (positions, normals, texture coordinates,
// 32-bit indices) and, with a texture, a PNG embedded in the binary chunk. Positions stay in
// mm; the node scales them by 0.001 to the metres glTF specifies. Frame and winding already
// match glTF's (y up, counter-clockwise front faces).
#include <cstring>

#include <nlohmann/json.hpp>

#include "image/atomic_file.hpp"
#include "mesh_arrays.hpp"
#include "png_memory.hpp"
#include "videt/relief/export.hpp"

namespace videt::relief {
namespace {

constexpr std::uint32_t kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr std::uint32_t kFloat = 5126, kUnsignedInt = 5125;

void pad_to_4(std::vector<std::uint8_t>& bytes, std::uint8_t fill) {
    while (bytes.size() % 4) bytes.push_back(fill);
}

template <typename T>
std::size_t append_view(std::vector<std::uint8_t>& bin, const std::vector<T>& data) {
    pad_to_4(bin, 0);
    const std::size_t offset = bin.size();
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
    bin.insert(bin.end(), bytes, bytes + data.size() * sizeof(T));
    return offset;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

}  // namespace

ExportSummary write_gltf(const std::string& path, const ReliefModel& model, const ImageU8& texture) {
    check_export_input(path, model, texture);
    MeshArrays mesh = mesh_arrays(model);
    ExportSummary summary;
    summary.format = ReliefFormat::gltf;
    summary.vertices = static_cast<std::int64_t>(mesh.vertex_count());
    summary.triangles = static_cast<std::int64_t>(mesh.triangle_count());
    summary.bounds = mesh.bounds();
    const bool textured = !texture.empty();
    for (std::size_t k = 1; k < mesh.uv.size(); k += 2) mesh.uv[k] = 1.0f - mesh.uv[k];  // glTF: v down

    using nlohmann::json;
    std::vector<std::uint8_t> bin;
    json views = json::array(), accessors = json::array();
    auto add_view = [&](std::size_t offset, std::size_t length, std::uint32_t target) {
        json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
        if (target) view["target"] = target;
        views.push_back(view);
        return views.size() - 1;
    };
    const std::size_t n = mesh.vertex_count();
    const auto& lo = summary.bounds.min_mm;
    const auto& hi = summary.bounds.max_mm;
    // Accessor bounds must be the float values themselves.
    const json pos_min = {static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z())};
    const json pos_max = {static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z())};
    std::size_t offset = append_view(bin, mesh.position);
    accessors.push_back({{"bufferView", add_view(offset, n * 12, kArrayBuffer)}, {"componentType", kFloat},
                         {"count", n}, {"type", "VEC3"}, {"min", pos_min}, {"max", pos_max}});
    offset = append_view(bin, mesh.normal);
    accessors.push_back({{"bufferView", add_view(offset, n * 12, kArrayBuffer)}, {"componentType", kFloat},
                         {"count", n}, {"type", "VEC3"}});
    json attributes = {{"POSITION", 0}, {"NORMAL", 1}};
    if (textured) {
        offset = append_view(bin, mesh.uv);
        accessors.push_back({{"bufferView", add_view(offset, n * 8, kArrayBuffer)}, {"componentType", kFloat},
                             {"count", n}, {"type", "VEC2"}});
        attributes["TEXCOORD_0"] = accessors.size() - 1;
    }
    offset = append_view(bin, mesh.index);
    accessors.push_back({{"bufferView", add_view(offset, mesh.index.size() * 4, kElementArrayBuffer)},
                         {"componentType", kUnsignedInt}, {"count", mesh.index.size()}, {"type", "SCALAR"}});
    const std::size_t index_accessor = accessors.size() - 1;

    json material = {{"name", "relief"}, {"doubleSided", true},
                     {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
    json doc = {{"asset", {{"version", "2.0"}, {"generator", "videt relief"}}},
                {"scene", 0},
                {"scenes", json::array({{{"nodes", {0}}}})},
                {"nodes", json::array({{{"name", "relief (mm, scaled to m)"}, {"mesh", 0}, {"scale", {0.001, 0.001, 0.001}}}})},
                {"meshes", json::array({{{"name", "relief"},
                                         {"primitives", json::array({{{"attributes", attributes},
                                                                      {"indices", index_accessor},
                                                                      {"material", 0},
                                                                      {"mode", 4}}})}}})}};
    if (textured) {
        const std::vector<std::uint8_t> png = encode_png(texture);
        offset = append_view(bin, png);
        doc["images"] = json::array({{{"bufferView", add_view(offset, png.size(), 0)}, {"mimeType", "image/png"}}});
        doc["samplers"] = json::array({{{"magFilter", 9729}, {"minFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33071}}});
        doc["textures"] = json::array({{{"sampler", 0}, {"source", 0}}});
        material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    } else {
        material["pbrMetallicRoughness"]["baseColorFactor"] = {0.8, 0.8, 0.8, 1.0};
    }
    doc["materials"] = json::array({material});
    pad_to_4(bin, 0);
    doc["bufferViews"] = views;
    doc["accessors"] = accessors;
    doc["buffers"] = json::array({{{"byteLength", bin.size()}}});

    const std::string text = doc.dump();
    std::vector<std::uint8_t> json_chunk(text.begin(), text.end());
    pad_to_4(json_chunk, ' ');
    std::vector<std::uint8_t> header;
    put_u32(header, 0x46546C67u);  // "glTF"
    put_u32(header, 2);
    put_u32(header, static_cast<std::uint32_t>(12 + 8 + json_chunk.size() + 8 + bin.size()));
    put_u32(header, static_cast<std::uint32_t>(json_chunk.size()));
    put_u32(header, 0x4E4F534Au);  // "JSON"
    std::vector<std::uint8_t> bin_header;
    put_u32(bin_header, static_cast<std::uint32_t>(bin.size()));
    put_u32(bin_header, 0x004E4942u);  // "BIN\0"

    AtomicFile file(path);
    file.write(header.data(), header.size());
    file.write(json_chunk.data(), json_chunk.size());
    file.write(bin_header.data(), bin_header.size());
    file.write(bin.data(), bin.size());
    file.commit();
    summary.files.push_back(path);
    return summary;
}

}  // namespace videt::relief
