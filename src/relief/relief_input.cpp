// Loading the relief to explore: a disparity map (PFM, PNG/PNM) or a saved PLY model.
#include "videt/relief/relief_input.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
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

}  // namespace

bool is_ply_model(const std::string& path) {
    detail::regular_file_size(path);  // before opening: a FIFO would wait for a writer
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    char magic[4] = {0, 0, 0, 0};
    in.read(magic, 4);
    return std::memcmp(magic, "ply\n", 4) == 0 || std::memcmp(magic, "ply\r", 4) == 0;
}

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
    if (is_ply_model(path)) {
        if (options.crop)
            throw ParameterError("ReliefInputOptions::crop_px", "applies to disparity maps, not to a PLY model (" + path + ")");
        return std::make_shared<const ReliefModel>(read_ply_relief(path));
    }
    options.params.validate();
    ImageF32 map = read_disparity(path, options.disparity_scale);
    if (options.crop) map = crop(map, options.crop_px, path);
    return std::make_shared<const ReliefModel>(build_from_disparity(map, options.params, path));
}

}  // namespace videt::relief
