// Reading back a relief model saved as Wavefront OBJ by this project's writer (export_obj.cpp):
// its `v x y z` lines, the vertices in the order write_obj wrote them; the rest (vt, vn, f,
// mtllib, usemtl, o, comments) is ignored. write_obj prints each coordinate as the shortest text
// that reads back as the same float (std::to_chars), so std::from_chars gives the very floats a
// PLY of the same model holds.
#include <charconv>
#include <cstring>
#include <fstream>

#include "core/input_file.hpp"
#include "import_grid.hpp"
#include "videt/error.hpp"
#include "videt/relief/import.hpp"

namespace videt::relief {
namespace {

constexpr std::size_t kMaxObjLine = 4096;  // bytes; write_obj's longest line is under 100

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The three numbers of a `v` line after its "v" (a fourth, w, or colours after them are ignored).
bool parse_vertex(const char* p, const char* end, float xyz[3]) {
    for (int c = 0; c < 3; ++c) {
        if (p == end || !is_blank(*p)) return false;
        while (p != end && is_blank(*p)) ++p;
        const auto [next, ec] = std::from_chars(p, end, xyz[c]);
        if (ec != std::errc() || next == p) return false;
        p = next;
    }
    return p == end || is_blank(*p);
}

}  // namespace

ReliefModel read_obj_relief(const std::string& path) {
    detail::regular_file_size(path);  // before opening: a FIFO would wait for a writer
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open");
    GridVertices v;
    char line[kMaxObjLine];
    for (long long number = 1;; ++number) {
        in.getline(line, sizeof line);
        if (in.fail() && !in.eof()) throw Error(path + ": OBJ line " + std::to_string(number) + " is longer than " +
                                                std::to_string(kMaxObjLine - 1) + " bytes");
        const std::size_t length = std::strlen(line);
        if (length >= 2 && line[0] == 'v' && is_blank(line[1])) {
            float xyz[3];
            if (!parse_vertex(line + 1, line + length, xyz))
                throw Error(path + ": OBJ line " + std::to_string(number) + " is not a vertex 'v X Y Z'");
            if (static_cast<std::int64_t>(v.x.size()) == kMaxReliefVertices)
                throw Error(path + ": OBJ has more than " + std::to_string(kMaxReliefVertices) + " vertices");
            v.x.push_back(xyz[0]);
            v.y.push_back(xyz[1]);
            v.z.push_back(xyz[2]);
        }
        if (in.eof()) break;
    }
    if (in.bad()) throw Error(path + ": cannot read");
    return relief_from_grid_vertices(path, "OBJ", v);
}

}  // namespace videt::relief
