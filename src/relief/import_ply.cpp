// Reading back a relief model saved as PLY by this project's writer (export_ply.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {

// A binary little-endian PLY whose vertices lie on a regular grid (x = i·s, y = j·s): back to
// the height grid, then through the model builder with an identity height curve.
ReliefModel read_ply_relief(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    std::string line;
    long long vertices = -1;
    bool in_vertex = false, binary_le = false;
    int stride = 0, ox = -1, oy = -1, oz = -1;
    for (int guard = 0; guard < 200; ++guard) {
        if (!std::getline(in, line)) throw Error(path + ": PLY header ends early");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream f(line);
        std::string word;
        f >> word;
        if (word == "format") {
            std::string fmt;
            f >> fmt;
            binary_le = fmt == "binary_little_endian";
        } else if (word == "element") {
            std::string name;
            long long count = 0;
            f >> name >> count;
            in_vertex = name == "vertex";
            if (in_vertex) vertices = count;
        } else if (word == "property" && in_vertex) {
            std::string type, name;
            f >> type >> name;
            int size = 0;
            if (type == "float" || type == "float32" || type == "int" || type == "uint" || type == "int32") size = 4;
            else if (type == "double" || type == "float64") size = 8;
            else if (type == "uchar" || type == "char" || type == "uint8" || type == "int8") size = 1;
            else if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") size = 2;
            else throw Error(path + ": unsupported PLY vertex property type '" + type + "'");
            const bool is_float = type == "float" || type == "float32";
            if (name == "x" || name == "y" || name == "z") {
                if (!is_float) throw Error(path + ": PLY vertex " + name + " must be float");
                (name == "x" ? ox : name == "y" ? oy : oz) = stride;
            }
            stride += size;
        } else if (word == "end_header") {
            break;
        }
    }
    if (!binary_le) throw Error(path + ": only binary little-endian PLY relief models are read (as videt writes them)");
    if (vertices <= 0 || ox < 0 || oy < 0 || oz < 0) throw Error(path + ": PLY without vertex x, y, z");
    if (vertices > kMaxImagePixels) throw Error(path + ": too many vertices");
    std::vector<unsigned char> raw(static_cast<std::size_t>(vertices) * stride);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (in.gcount() != static_cast<std::streamsize>(raw.size())) throw Error(path + ": PLY vertex data is truncated");
    std::vector<float> xs(vertices), ys(vertices), zs(vertices);
    for (long long v = 0; v < vertices; ++v) {
        std::memcpy(&xs[v], raw.data() + v * stride + ox, 4);
        std::memcpy(&ys[v], raw.data() + v * stride + oy, 4);
        std::memcpy(&zs[v], raw.data() + v * stride + oz, 4);
        if (!std::isfinite(xs[v]) || !std::isfinite(ys[v]) || !std::isfinite(zs[v]) || xs[v] < -1e-3f || ys[v] < -1e-3f)
            throw Error(path + ": PLY vertex " + std::to_string(v) + " is not a relief grid point");
    }
    // Grid spacing: the smallest gap between distinct x (or y) values.
    auto smallest_gap = [](std::vector<float> v) {
        std::sort(v.begin(), v.end());
        double gap = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < v.size(); ++k)
            if (v[k] - v[k - 1] > 1e-4) gap = std::min(gap, static_cast<double>(v[k] - v[k - 1]));
        return gap;
    };
    const double gap = std::min(smallest_gap(xs), smallest_gap(ys));
    if (!std::isfinite(gap) || !(gap > 0.0)) throw Error(path + ": PLY vertices do not form a relief grid");
    const double max_x = *std::max_element(xs.begin(), xs.end()), max_y = *std::max_element(ys.begin(), ys.end());
    // Refined over the whole width (a float gap alone drifts by a fraction of a cell across it).
    const double s = max_x > gap ? max_x / std::round(max_x / gap) : gap;
    const long long cols = std::llround(max_x / s) + 1, rows = std::llround(max_y / s) + 1;
    if (cols < 2 || rows < 2 || cols > kMaxImageSide || rows > kMaxImageSide)
        throw Error(path + ": PLY vertices do not form a relief grid");
    ImageF32 heights(static_cast<int>(cols), static_cast<int>(rows), 1, std::numeric_limits<float>::infinity());
    float top = 0.0f;
    for (long long v = 0; v < vertices; ++v) {
        const double fi = xs[v] / s, fj = ys[v] / s;
        const long long i = std::llround(fi), j = std::llround(fj);
        if (std::abs(fi - i) > 0.01 || std::abs(fj - j) > 0.01)
            throw Error(path + ": PLY vertex " + std::to_string(v) + " is off the relief grid");
        heights(static_cast<int>(i), static_cast<int>(rows - 1 - j)) = std::max(zs[v], 0.0f);
        top = std::max(top, zs[v]);
    }
    ReliefParams p;
    p.step_px = 1;
    p.width_mm = s * static_cast<double>(cols - 1);
    p.height_mm = top > 0.0f ? top : 1.0;
    p.mapping.kind = HeightMapKind::linear;
    p.mapping.fixed_range = true;
    p.mapping.disparity_min_px = 0.0;
    p.mapping.disparity_max_px = p.height_mm;  // height = disparity: the identity
    p.invalid = InvalidSamples::drop_cells;
    return ReliefModel::build(heights, p);
}

}  // namespace videt::relief
