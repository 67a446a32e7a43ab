// Loading the relief to explore: a disparity map (PFM, PNG/PNM) or a saved model (PLY, OBJ, GLB).
#include "videt/relief/relief_input.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/checked.hpp"
#include "core/input_file.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {
namespace {

ImageF32 crop(const ImageF32& map, const std::array<int, 4>& r, const std::string& path) {
    const std::int64_t x = r[0], y = r[1], w = r[2], h = r[3];  // 64-bit: x + w cannot overflow
    if (x < 0 || y < 0 || w < 2 || h < 2 || !detail::span_fits(x, w, map.width()) || !detail::span_fits(y, h, map.height()))
        throw ParameterError("ReliefInputOptions::crop_px",
                             "region " + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + "," +
                                 std::to_string(h) + " does not fit in " + path + " (" + std::to_string(map.width()) +
                                 "x" + std::to_string(map.height()) + ", at least 2x2 px)");
    ImageF32 out(r[2], r[3], 1);
    for (int j = 0; j < r[3]; ++j)
        for (int i = 0; i < r[2]; ++i) out(i, j) = map(r[0] + i, r[1] + j);
    return out;
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// The first bytes of the file (fewer where it is shorter).
std::string file_head(const std::string& path) {
    detail::regular_file_size(path);  // before opening: a FIFO would wait for a writer
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    std::string head(8, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    return head;
}

bool starts_with(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

// Whether the head is that of a map read_disparity reads: PFM, PNG, PNM (a JPEG too, which it
// refuses with its own line).
bool looks_like_map(const std::string& head) {
    if (head.size() >= 2 && head[0] == 'P' && std::strchr("fF2356", head[1]) != nullptr && head[1] != '\0') return true;
    if (starts_with(head, "\x89PNG")) return true;
    return head.size() >= 3 && static_cast<unsigned char>(head[0]) == 0xFF && static_cast<unsigned char>(head[1]) == 0xD8 &&
           static_cast<unsigned char>(head[2]) == 0xFF;
}

constexpr const char* kReadsWhat = "give a disparity map (PFM, or PNG/PNM with a disparity scale) or a relief model "
                                   "written by videt relief as PLY, OBJ or GLB";

}  // namespace

ReliefInputKind relief_input_kind(const std::string& path) {
    const std::string head = file_head(path), ext = lower_extension(path);
    if (starts_with(head, "ply\n") || starts_with(head, "ply\r")) return ReliefInputKind::ply;
    if (starts_with(head, "glTF")) return ReliefInputKind::glb;
    if (looks_like_map(head)) return ReliefInputKind::disparity;
    if (ext == ".obj") return ReliefInputKind::obj;
    if (ext == ".stl" || starts_with(head, "solid"))
        throw Error(path + ": an STL model is not read (STL keeps no relief grid: dropped cells lie flat, a base under "
                           "them); " + kReadsWhat + " (videt relief -o MODEL.ply)");
    if (ext == ".wrl" || starts_with(head, "#VRML"))
        throw Error(path + ": a VRML model is not read; " + std::string(kReadsWhat) + " (videt relief -o MODEL.ply)");
    if (ext == ".gltf")
        throw Error(path + ": a text glTF is not read; " + std::string(kReadsWhat) + " (videt relief -o MODEL.glb)");
    throw Error(path + ": unrecognised signature; " + std::string(kReadsWhat));
}

bool is_relief_model(const std::string& path) { return relief_input_kind(path) != ReliefInputKind::disparity; }

std::array<int, 4> parse_crop(const std::string& text, const std::string& parameter) {
    std::array<int, 4> r{};
    const char* p = text.c_str();
    for (int k = 0; k < 4; ++k) {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(p, &end, 10);
        const bool number = end != p && errno == 0 && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
        if (!number || *end != (k < 3 ? ',' : '\0'))
            throw ParameterError(parameter, "expected X,Y,WIDTH,HEIGHT in pixels, each an integer (got '" + text + "')");
        r[k] = static_cast<int>(v);
        p = end + 1;
    }
    return r;
}

ReliefModel build_from_disparity(const ImageF32& map, const ReliefParams& params, const std::string& path) {
    params.validate();  // a bad parameter is named as such, not as the file's fault
    try {
        return ReliefModel::build(map, params);
    } catch (const ParameterError&) {
        throw;
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
}

std::shared_ptr<const ReliefModel> load_relief_input(const std::string& path, const ReliefInputOptions& options) {
    const ReliefInputKind kind = relief_input_kind(path);
    if (kind != ReliefInputKind::disparity) {
        if (options.crop)
            throw ParameterError("ReliefInputOptions::crop_px", "applies to disparity maps, not to a relief model (" + path + ")");
        switch (kind) {
            case ReliefInputKind::ply: return std::make_shared<const ReliefModel>(read_ply_relief(path));
            case ReliefInputKind::obj: return std::make_shared<const ReliefModel>(read_obj_relief(path));
            case ReliefInputKind::glb: return std::make_shared<const ReliefModel>(read_glb_relief(path));
            case ReliefInputKind::disparity: break;
        }
    }
    options.params.validate();
    ImageF32 map = read_disparity(path, options.disparity_scale);
    if (options.crop) map = crop(map, options.crop_px, path);
    return std::make_shared<const ReliefModel>(build_from_disparity(map, options.params, path));
}

}  // namespace videt::relief
