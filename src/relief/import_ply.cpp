// Reading back a relief model saved as PLY by this project's writer (export_ply.cpp): the
// vertices' x, y, z from the binary little-endian vertex element, the rest ignored.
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
#include "import_grid.hpp"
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

// The vertex data, its size checked against the file's before anything is allocated.
GridVertices read_vertices(const std::string& path, std::ifstream& in, const PlyVertexLayout& layout, std::int64_t file_bytes) {
    std::int64_t bytes = 0;
    if (!detail::checked_mul(layout.count, layout.stride, bytes) || !detail::span_fits(layout.data_offset, bytes, file_bytes))
        throw Error(path + ": PLY vertex data is truncated (the header declares " + std::to_string(layout.count) +
                    " vertices of " + std::to_string(layout.stride) + " bytes; the file holds " +
                    std::to_string(std::max<std::int64_t>(file_bytes - layout.data_offset, 0)) + " bytes after it)");
    const auto n = static_cast<std::size_t>(layout.count);
    GridVertices v{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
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
        }
    }
    return v;
}

}  // namespace

ReliefModel read_ply_relief(const std::string& path) {
    const std::int64_t file_bytes = detail::input_file_size(path, std::numeric_limits<std::int64_t>::max(), "PLY file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    const PlyVertexLayout layout = read_header(path, in);
    return relief_from_grid_vertices(path, "PLY", read_vertices(path, in, layout, file_bytes));
}

}  // namespace videt::relief
