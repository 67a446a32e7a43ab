// Reading back a relief model saved as PLY by this project's writer (export_ply.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "core/checked.hpp"
#include "core/input_file.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {
namespace {

// What the header says about the vertices: their count, the bytes of each, where x, y, z are.
struct PlyVertexLayout {
    std::int64_t count = -1;
    int stride = 0, ox = -1, oy = -1, oz = -1;
    std::int64_t data_offset = 0;  // bytes from the file's start to the first vertex
};

int property_size(const std::string& type) {
    if (type == "float" || type == "float32" || type == "int" || type == "uint" || type == "int32" || type == "uint32")
        return 4;
    if (type == "double" || type == "float64") return 8;
    if (type == "uchar" || type == "char" || type == "uint8" || type == "int8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    return 0;
}

// A count from the header: a plain decimal integer, at most `limit`.
std::int64_t parse_count(const std::string& path, const std::string& text, std::int64_t limit, const char* what) {
    std::int64_t v = 0;
    bool ok = !text.empty() && text.size() <= 18;
    for (const char c : text) ok = ok && c >= '0' && c <= '9';
    if (ok) v = std::stoll(text);
    if (!ok || v > limit)
        throw Error(path + ": PLY " + what + " '" + text + "' is not a count from 0 to " + std::to_string(limit));
    return v;
}

PlyVertexLayout read_header(const std::string& path, std::ifstream& in) {
    PlyVertexLayout layout;
    bool binary_le = false, in_vertex = false;
    int elements = 0;
    std::string line;
    for (int guard = 0;; ++guard) {
        if (guard == 200 || !std::getline(in, line)) throw Error(path + ": PLY header ends early (no end_header)");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream f(line);
        std::string word;
        f >> word;
        if (word == "format") {
            std::string fmt;
            f >> fmt;
            binary_le = fmt == "binary_little_endian";
        } else if (word == "element") {
            std::string name, count;
            f >> name >> count;
            in_vertex = name == "vertex";
            if (in_vertex && elements > 0)
                throw Error(path + ": the PLY vertex element must come first (as videt writes it)");
            if (in_vertex) layout.count = parse_count(path, count, kMaxReliefVertices, "vertex count");
            ++elements;
        } else if (word == "property" && in_vertex) {
            std::string type, name;
            f >> type >> name;
            const int size = property_size(type);
            if (size == 0) throw Error(path + ": unsupported PLY vertex property type '" + type + "'");
            if (name == "x" || name == "y" || name == "z") {
                if (type != "float" && type != "float32") throw Error(path + ": PLY vertex " + name + " must be float");
                (name == "x" ? layout.ox : name == "y" ? layout.oy : layout.oz) = layout.stride;
            }
            layout.stride += size;  // at most 200 properties of 8 bytes: no overflow
        } else if (word == "end_header") {
            break;
        }
    }
    if (!binary_le) throw Error(path + ": only binary little-endian PLY relief models are read (as videt writes them)");
    if (layout.count <= 0 || layout.ox < 0 || layout.oy < 0 || layout.oz < 0)
        throw Error(path + ": PLY without vertex x, y, z");
    layout.data_offset = static_cast<std::int64_t>(in.tellg());
    return layout;
}

struct Vertices {
    std::vector<float> x, y, z;
};

// The vertex data, its size checked against the file's before anything is allocated.
Vertices read_vertices(const std::string& path, std::ifstream& in, const PlyVertexLayout& layout, std::int64_t file_bytes) {
    std::int64_t bytes = 0;
    if (!detail::checked_mul(layout.count, layout.stride, bytes) || !detail::span_fits(layout.data_offset, bytes, file_bytes))
        throw Error(path + ": PLY vertex data is truncated (the header declares " + std::to_string(layout.count) +
                    " vertices of " + std::to_string(layout.stride) + " bytes; the file holds " +
                    std::to_string(std::max<std::int64_t>(file_bytes - layout.data_offset, 0)) + " bytes after it)");
    const auto n = static_cast<std::size_t>(layout.count);
    Vertices v{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
    const auto stride = static_cast<std::size_t>(layout.stride);
    const std::size_t chunk = std::max<std::size_t>(1, (std::size_t{1} << 20) / stride);  // vertices read at once
    std::vector<unsigned char> raw(std::min(n, chunk) * stride);
    for (std::size_t first = 0; first < n; first += chunk) {
        const std::size_t count = std::min(chunk, n - first);
        in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(count * stride));
        if (in.gcount() != static_cast<std::streamsize>(count * stride)) throw Error(path + ": PLY vertex data is truncated");
        for (std::size_t k = first; k < first + count; ++k) {
            const unsigned char* row = raw.data() + (k - first) * stride;
            std::memcpy(&v.x[k], row + layout.ox, 4);
            std::memcpy(&v.y[k], row + layout.oy, 4);
            std::memcpy(&v.z[k], row + layout.oz, 4);
            if (!std::isfinite(v.x[k]) || !std::isfinite(v.y[k]) || !std::isfinite(v.z[k]) || v.x[k] < -1e-3f ||
                v.y[k] < -1e-3f)
                throw Error(path + ": PLY vertex " + std::to_string(k) + " is not a relief grid point");
        }
    }
    return v;
}

// The grid the vertices lie on: spacing s (mm) and size, each checked before it is used.
struct Grid {
    double s = 0.0;
    std::int64_t cols = 0, rows = 0;
};

Grid fit_grid(const std::string& path, const Vertices& v) {
    // Spacing: the smallest gap between distinct x (or y) values.
    auto smallest_gap = [](std::vector<float> values) {
        std::sort(values.begin(), values.end());
        double gap = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < values.size(); ++k)
            if (values[k] - values[k - 1] > 1e-4) gap = std::min(gap, static_cast<double>(values[k] - values[k - 1]));
        return gap;
    };
    const double gap = std::min(smallest_gap(v.x), smallest_gap(v.y));
    if (!std::isfinite(gap) || !(gap > 0.0)) throw Error(path + ": PLY vertices do not form a relief grid");
    const double max_x = *std::max_element(v.x.begin(), v.x.end()), max_y = *std::max_element(v.y.begin(), v.y.end());
    std::int64_t cells_x = 0, cells_y = 0;  // in range before anything is converted to an integer
    if (!detail::rounded_within(max_x / gap, -kMaxImageSide, kMaxImageSide, cells_x) ||
        !detail::rounded_within(max_y / gap, -kMaxImageSide, kMaxImageSide, cells_y))
        throw Error(path + ": PLY vertices span more than " + std::to_string(kMaxImageSide) +
                    " grid cells a side (spacing " + std::to_string(gap) + " mm)");
    Grid g;
    // Refined over the whole width (a float gap alone drifts by a fraction of a cell across it).
    g.s = max_x > gap ? max_x / static_cast<double>(cells_x) : gap;
    if (!detail::rounded_within(max_x / g.s, 0, kMaxImageSide - 1, g.cols) ||
        !detail::rounded_within(max_y / g.s, 0, kMaxImageSide - 1, g.rows))
        throw Error(path + ": PLY vertices do not form a relief grid");
    ++g.cols;
    ++g.rows;
    if (g.cols < 2 || g.rows < 2) throw Error(path + ": PLY vertices do not form a relief grid");
    if (g.cols * g.rows > kMaxReliefGridPoints)
        throw Error(path + ": PLY vertices span a " + std::to_string(g.cols) + "x" + std::to_string(g.rows) +
                    " grid, more than the limit of " + std::to_string(kMaxReliefGridPoints) + " points");
    return g;
}

}  // namespace

// A binary little-endian PLY whose vertices lie on a regular grid (x = i·s, y = j·s): back to
// the height grid, then through the model builder with an identity height curve.
ReliefModel read_ply_relief(const std::string& path) {
    const std::int64_t file_bytes = detail::input_file_size(path, std::numeric_limits<std::int64_t>::max(), "PLY file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    const PlyVertexLayout layout = read_header(path, in);
    const Vertices v = read_vertices(path, in, layout, file_bytes);
    const Grid g = fit_grid(path, v);
    ImageF32 heights(static_cast<int>(g.cols), static_cast<int>(g.rows), 1, std::numeric_limits<float>::infinity());
    float top = 0.0f;
    for (std::size_t k = 0; k < v.x.size(); ++k) {
        const double fi = v.x[k] / g.s, fj = v.y[k] / g.s;
        const long long i = std::llround(fi), j = std::llround(fj);  // |fi|, |fj| <= the grid's side + 1
        if (std::abs(fi - i) > 0.01 || std::abs(fj - j) > 0.01 || i < 0 || j < 0 || i >= g.cols || j >= g.rows)
            throw Error(path + ": PLY vertex " + std::to_string(k) + " is off the relief grid");
        heights(static_cast<int>(i), static_cast<int>(g.rows - 1 - j)) = std::max(v.z[k], 0.0f);
        top = std::max(top, v.z[k]);
    }
    ReliefParams p;
    p.step_px = 1;
    p.width_mm = g.s * static_cast<double>(g.cols - 1);
    p.height_mm = top > 0.0f ? top : 1.0;
    p.mapping.kind = HeightMapKind::linear;
    p.mapping.fixed_range = true;
    p.mapping.disparity_min_px = 0.0;
    p.mapping.disparity_max_px = p.height_mm;  // height = disparity: the identity
    p.invalid = InvalidSamples::drop_cells;
    return ReliefModel::build(heights, p);
}

}  // namespace videt::relief
