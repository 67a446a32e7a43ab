// Loading the relief to explore: a disparity map (PFM, PNG/PNM) or a saved PLY model.
#include "videt/relief/relief_input.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>

#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {
namespace {

bool is_ply(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    char magic[4] = {0, 0, 0, 0};
    in.read(magic, 4);
    return std::memcmp(magic, "ply\n", 4) == 0 || std::memcmp(magic, "ply\r", 4) == 0;
}

ImageF32 crop(const ImageF32& map, const std::array<int, 4>& r, const std::string& path) {
    const int x = r[0], y = r[1], w = r[2], h = r[3];
    if (x < 0 || y < 0 || w < 2 || h < 2 || x + w > map.width() || y + h > map.height())
        throw ParameterError("ReliefInputOptions::crop_px",
                             "region " + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + "," +
                                 std::to_string(h) + " does not fit in " + path + " (" + std::to_string(map.width()) +
                                 "x" + std::to_string(map.height()) + ", at least 2x2 px)");
    ImageF32 out(w, h, 1);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) out(i, j) = map(x + i, y + j);
    return out;
}

}  // namespace

std::array<int, 4> parse_crop(const std::string& text, const std::string& parameter) {
    std::array<int, 4> r{};
    char extra = 0;
    if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r[0], &r[1], &r[2], &r[3], &extra) != 4)
        throw ParameterError(parameter, "expected X,Y,WIDTH,HEIGHT in pixels (got '" + text + "')");
    return r;
}

std::shared_ptr<const ReliefModel> load_relief_input(const std::string& path, const ReliefInputOptions& options) {
    if (is_ply(path)) {
        if (options.crop)
            throw ParameterError("ReliefInputOptions::crop_px", "applies to disparity maps, not to a PLY model (" + path + ")");
        return std::make_shared<const ReliefModel>(read_ply_relief(path));
    }
    options.params.validate();
    ImageF32 map = read_disparity(path, options.disparity_scale);
    if (options.crop) map = crop(map, options.crop_px, path);
    return std::make_shared<const ReliefModel>(ReliefModel::build(map, options.params));
}

}  // namespace videt::relief
