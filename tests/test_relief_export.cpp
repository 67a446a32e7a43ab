// Exports read back by independent readers: the Khronos glTF validator, ADMesh, tovrmlx3d
// (view3dscene) and tinyobjloader where installed (skipped with a message otherwise), plus
// plain readers written here for GLB, STL, PLY and VRML. Every file's bounding box must be the
// requested size within 0.1 mm.
#include "videt/relief/export.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <tuple>

#include "relief_support.hpp"
#include "require_tool.hpp"
#include "videt/error.hpp"

#ifdef VIDET_HAVE_TINYOBJLOADER
#include <tiny_obj_loader.h>
#endif

using namespace videt;
using namespace videt::relief;

namespace {

constexpr double kWidthMm = 160.0, kHeightMm = 30.0, kBaseMm = 4.0;

const ReliefModel& teddy_model(InvalidSamples invalid = InvalidSamples::fill_background) {
    static const ReliefModel filled = [] {
        ReliefParams p;
        p.step_px = 3;
        p.width_mm = kWidthMm;
        p.height_mm = kHeightMm;
        return ReliefModel::build(relief_test::load_gt_disparity("teddy"), p);
    }();
    static const ReliefModel dropped = [] {
        ReliefParams p;
        p.step_px = 3;
        p.width_mm = kWidthMm;
        p.height_mm = kHeightMm;
        p.invalid = InvalidSamples::drop_cells;
        return ReliefModel::build(relief_test::load_gt_disparity("teddy"), p);
    }();
    return invalid == InvalidSamples::drop_cells ? dropped : filled;
}

const ImageU8& teddy_texture() {
    static const ImageU8 texture = relief_test::load_left("teddy");
    return texture;
}

void expect_requested_size(const Vec3& lo, const Vec3& hi, const ReliefModel& m, double z_min = 0.0) {
    EXPECT_NEAR(lo.x(), 0.0, 0.1);
    EXPECT_NEAR(hi.x(), kWidthMm, 0.1);
    EXPECT_NEAR(lo.y(), 0.0, 0.1);
    EXPECT_NEAR(hi.y(), m.extent_y_mm(), 0.1);
    EXPECT_NEAR(lo.z(), z_min, 0.1);
    EXPECT_NEAR(hi.z(), kHeightMm, 0.1);
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
    const std::string text = relief_test::read_text(path);
    return {text.begin(), text.end()};
}

template <typename T>
T get(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Every file in `dir`, by name.
std::vector<std::string> listing(const relief_test::ScratchDir& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string source_dir() { return VIDET_SOURCE_DIR; }

}  // namespace

TEST(ReliefExport, GlbHasTheModelsGeometryAndEmbeddedTexture) {
    relief_test::ScratchDir dir;
    const ReliefModel& m = teddy_model();
    const ExportSummary s = write_relief(dir / "teddy.glb", m, teddy_texture());
    EXPECT_EQ(s.format, ReliefFormat::gltf);
    EXPECT_EQ(s.vertices, m.stats().vertices);
    EXPECT_EQ(s.triangles, m.stats().triangles);
    const std::vector<std::uint8_t> glb = read_bytes(dir / "teddy.glb");
    ASSERT_GT(glb.size(), 28u);
    EXPECT_EQ(std::memcmp(glb.data(), "glTF", 4), 0);
    EXPECT_EQ(get<std::uint32_t>(&glb[4]), 2u);
    EXPECT_EQ(get<std::uint32_t>(&glb[8]), glb.size());
    const std::uint32_t json_length = get<std::uint32_t>(&glb[12]);
    EXPECT_EQ(std::memcmp(&glb[16], "JSON", 4), 0);
    const auto doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
    const std::size_t bin_at = 20 + json_length;
    EXPECT_EQ(std::memcmp(&glb[bin_at + 4], "BIN\0", 4), 0);
    const auto& primitive = doc["meshes"][0]["primitives"][0];
    const auto& position = doc["accessors"][primitive["attributes"]["POSITION"].get<int>()];
    EXPECT_EQ(position["count"].get<std::int64_t>(), m.stats().vertices);
    EXPECT_EQ(doc["accessors"][primitive["indices"].get<int>()]["count"].get<std::int64_t>(), 3 * m.stats().triangles);
    const auto& lo = position["min"];
    const auto& hi = position["max"];
    expect_requested_size(Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2]), m);
    EXPECT_DOUBLE_EQ(doc["nodes"][0]["scale"][0].get<double>(), 0.001);  // mm → m
    // The embedded image is a PNG.
    const auto& view = doc["bufferViews"][doc["images"][0]["bufferView"].get<int>()];
    const std::size_t image_at = bin_at + 8 + view["byteOffset"].get<std::size_t>();
    EXPECT_EQ(std::memcmp(&glb[image_at], "\x89PNG", 4), 0);
}

TEST(ReliefExport, GlbPassesTheKhronosValidator) {
    const std::string script = source_dir() + "/tools/gltf_validate.js";
    if (!relief_test::have_program("node"))
        VIDET_SKIP_WITHOUT("node is not installed: cannot run the Khronos glTF validator");
    if (!std::filesystem::exists(source_dir() + "/tools/gltf/node_modules/gltf-validator/package.json"))
        VIDET_SKIP_WITHOUT("gltf-validator is not installed under tools/gltf (scripts/setup.sh installs it with npm)");
    relief_test::ScratchDir dir;
    write_relief(dir / "textured.glb", teddy_model(), teddy_texture());
    write_relief(dir / "plain.glb", teddy_model(InvalidSamples::drop_cells));
    for (const char* name : {"textured.glb", "plain.glb"}) {
        const auto r = relief_test::run_command("node '" + script + "' '" + (dir / name) + "'", dir);
        ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.out << r.err;
        const auto report = nlohmann::json::parse(r.out);
        EXPECT_EQ(report["issues"]["numErrors"].get<int>(), 0) << r.out;
        EXPECT_EQ(report["issues"]["numWarnings"].get<int>(), 0) << r.out;
        EXPECT_EQ(report["info"]["totalTriangleCount"].get<std::int64_t>(), teddy_model(std::string(name) == "plain.glb"
                                                                                             ? InvalidSamples::drop_cells
                                                                                             : InvalidSamples::fill_background)
                                                                                 .stats()
                                                                                 .triangles);
    }
}

// A closed, consistently oriented solid: each directed edge once, its reverse once.
void expect_closed_solid(const std::string& path, const ReliefModel& m, std::uint32_t expected_facets) {
    const std::vector<std::uint8_t> stl = read_bytes(path);
    ASSERT_GE(stl.size(), 84u);
    EXPECT_NE(std::memcmp(stl.data(), "solid", 5), 0) << "a binary STL must not start with 'solid'";
    const std::uint32_t n = get<std::uint32_t>(&stl[80]);
    ASSERT_EQ(stl.size(), 84u + 50u * n);
    EXPECT_EQ(n, expected_facets);
    using P = std::tuple<float, float, float>;
    std::map<std::pair<P, P>, int> edges;
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    int inconsistent_normals = 0;
    for (std::uint32_t f = 0; f < n; ++f) {
        const std::uint8_t* rec = &stl[84 + 50 * f];
        const Vec3 normal(get<float>(rec), get<float>(rec + 4), get<float>(rec + 8));
        P v[3];
        Vec3 q[3];
        for (int k = 0; k < 3; ++k) {
            const std::uint8_t* c = rec + 12 + 12 * k;
            v[k] = P{get<float>(c), get<float>(c + 4), get<float>(c + 8)};
            q[k] = Vec3(get<float>(c), get<float>(c + 4), get<float>(c + 8));
            lo = lo.cwiseMin(q[k]);
            hi = hi.cwiseMax(q[k]);
        }
        if ((q[1] - q[0]).cross(q[2] - q[0]).dot(normal) <= 0) ++inconsistent_normals;
        for (int k = 0; k < 3; ++k) ++edges[{v[k], v[(k + 1) % 3]}];
    }
    EXPECT_EQ(inconsistent_normals, 0);
    int unmatched = 0, repeated = 0;
    for (const auto& [edge, count] : edges) {
        if (count != 1) ++repeated;
        const auto reverse = edges.find({edge.second, edge.first});
        if (reverse == edges.end() || reverse->second != 1) ++unmatched;
    }
    EXPECT_EQ(unmatched, 0);
    EXPECT_EQ(repeated, 0);
    expect_requested_size(lo, hi, m, -kBaseMm);
}

TEST(ReliefExport, StlIsAClosedSolidWithBase) {
    relief_test::ScratchDir dir;
    for (const auto invalid : {InvalidSamples::fill_background, InvalidSamples::drop_cells}) {
        const ReliefModel& m = teddy_model(invalid);
        const ExportSummary s = write_relief(dir / "teddy.stl", m, teddy_texture(), ExportOptions{kBaseMm});
        const std::int64_t cells = static_cast<std::int64_t>(m.columns() - 1) * (m.rows() - 1);
        const std::int64_t perimeter = 2 * (m.columns() - 1 + m.rows() - 1);
        EXPECT_EQ(s.triangles, 2 * cells + 3 * perimeter);
        expect_closed_solid(dir / "teddy.stl", m, static_cast<std::uint32_t>(s.triangles));
        EXPECT_NEAR(s.bounds.min_mm.z(), -kBaseMm, 1e-6);
    }
}

TEST(ReliefExport, StlPassesAdmesh) {
    if (!relief_test::have_program("admesh")) VIDET_SKIP_WITHOUT("admesh is not installed (Debian package admesh)");
    relief_test::ScratchDir dir;
    for (const auto invalid : {InvalidSamples::fill_background, InvalidSamples::drop_cells}) {
        write_relief(dir / "teddy.stl", teddy_model(invalid), {}, ExportOptions{kBaseMm});
        const auto r = relief_test::run_command("admesh '" + (dir / "teddy.stl") + "'", dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        // "Name : original final" rows of ADMesh's report; the original column must be clean.
        auto value = [&](const std::string& label) {
            const std::size_t at = r.out.find(label);
            if (at == std::string::npos) return -1;
            const std::size_t colon = r.out.find(':', at + label.size());
            if (colon == std::string::npos) return -1;
            return std::atoi(r.out.c_str() + colon + 1);  // skips the spaces before the number
        };
        EXPECT_EQ(value("Number of parts"), 1) << r.out;
        EXPECT_EQ(value("Facets with 1 disconnected edge"), 0) << r.out;  // a hole's rim
        EXPECT_EQ(value("Facets with 2 disconnected edges"), 0) << r.out;
        EXPECT_EQ(value("Facets with 3 disconnected edges"), 0) << r.out;
        EXPECT_EQ(value("Total disconnected facets"), 0) << r.out;
        EXPECT_EQ(value("Degenerate facets"), 0) << r.out;
        EXPECT_EQ(value("Edges fixed"), 0) << r.out;
        EXPECT_EQ(value("Facets removed"), 0) << r.out;
        EXPECT_EQ(value("Facets added"), 0) << r.out;  // nothing to fill: no holes
        EXPECT_EQ(value("Facets reversed"), 0) << r.out;
        EXPECT_EQ(value("Backwards edges"), 0) << r.out;
        EXPECT_EQ(value("Normals fixed"), 0) << r.out;
        EXPECT_NE(r.out.find("Max X =  160.000000"), std::string::npos) << r.out;
    }
}

TEST(ReliefExport, VrmlHasTheTexturedModel) {
    relief_test::ScratchDir dir;
    const ReliefModel& m = teddy_model();
    const ExportSummary s = write_relief(dir / "teddy.wrl", m, teddy_texture());
    ASSERT_EQ(s.files.size(), 2u);
    EXPECT_EQ(s.files[0], dir / "teddy_texture.png");
    EXPECT_EQ(read_image8(dir / "teddy_texture.png"), teddy_texture());
    const std::string text = relief_test::read_text(dir / "teddy.wrl");
    EXPECT_EQ(text.rfind("#VRML V2.0 utf8\n", 0), 0u);
    EXPECT_NE(text.find("ImageTexture { url [ \"teddy_texture.png\" ]"), std::string::npos);
    EXPECT_NE(text.find("TextureCoordinate"), std::string::npos);
    // Read the coordinates back: count and bounding box.
    const std::size_t begin = text.find("coord Coordinate { point [") + 26;
    const std::size_t end = text.find("]", begin);
    std::istringstream points(text.substr(begin, end - begin));
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    std::int64_t count = 0;
    double x, y, z;
    char comma;
    while (points >> x >> y >> z >> comma) {
        lo = lo.cwiseMin(Vec3(x, y, z));
        hi = hi.cwiseMax(Vec3(x, y, z));
        ++count;
    }
    EXPECT_EQ(count, m.stats().vertices);
    expect_requested_size(lo, hi, m);
}

TEST(ReliefExport, VrmlIsReadByTovrmlx3dWithoutErrorOrWarning) {
    if (!relief_test::have_program("tovrmlx3d"))
        VIDET_SKIP_WITHOUT("tovrmlx3d is not installed (Debian package view3dscene)");
    relief_test::ScratchDir dir;
    write_relief(dir / "textured.wrl", teddy_model(), teddy_texture());
    write_relief(dir / "plain.wrl", teddy_model(InvalidSamples::drop_cells));
    for (const char* name : {"textured.wrl", "plain.wrl"}) {
        const auto r = relief_test::run_command("cd '" + dir.path().string() + "' && tovrmlx3d " + name, dir);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(r.err, "") << name;  // no error, no warning
        EXPECT_NE(r.out.find("IndexedFaceSet"), std::string::npos);
        if (std::string(name) == "textured.wrl") {
            EXPECT_NE(r.out.find("ImageTexture"), std::string::npos);
            EXPECT_NE(r.out.find("TextureCoordinate"), std::string::npos);
        }
    }
}

TEST(ReliefExport, ObjIsReadByTinyobjloader) {
#ifndef VIDET_HAVE_TINYOBJLOADER
    VIDET_SKIP_WITHOUT("tinyobjloader is not installed (Debian package libtinyobjloader-dev)");
#else
    relief_test::ScratchDir dir;
    const ReliefModel& m = teddy_model();
    const ExportSummary s = write_relief(dir / "teddy.obj", m, teddy_texture());
    EXPECT_EQ(s.files, (std::vector<std::string>{dir / "teddy_texture.png", dir / "teddy.mtl", dir / "teddy.obj"}));
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, (dir / "teddy.obj").c_str(),
                                     (dir.path().string() + "/").c_str(), true);
    ASSERT_TRUE(ok) << err;
    EXPECT_EQ(warn, "");
    EXPECT_EQ(err, "");
    const auto n = static_cast<std::size_t>(m.stats().vertices);
    EXPECT_EQ(attrib.vertices.size(), 3 * n);
    EXPECT_EQ(attrib.normals.size(), 3 * n);
    EXPECT_EQ(attrib.texcoords.size(), 2 * n);
    ASSERT_EQ(shapes.size(), 1u);
    EXPECT_EQ(shapes[0].mesh.indices.size(), 3 * static_cast<std::size_t>(m.stats().triangles));
    ASSERT_EQ(materials.size(), 1u);
    EXPECT_EQ(materials[0].diffuse_texname, "teddy_texture.png");
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (std::size_t k = 0; k < attrib.vertices.size(); k += 3) {
        const Vec3 p(attrib.vertices[k], attrib.vertices[k + 1], attrib.vertices[k + 2]);
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    expect_requested_size(lo, hi, m);
    // Faces keep the model's orientation: counter-clockwise from +z.
    for (std::size_t k = 0; k < shapes[0].mesh.indices.size(); k += 3) {
        Vec3 v[3];
        for (int c = 0; c < 3; ++c) {
            const int i = shapes[0].mesh.indices[k + c].vertex_index;
            v[c] = Vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
        }
        ASSERT_GT((v[1] - v[0]).cross(v[2] - v[0]).z(), 0.0);
    }
#endif
}

TEST(ReliefExport, PlyReadsBackWithColours) {
    relief_test::ScratchDir dir;
    const ReliefModel& m = teddy_model();
    write_relief(dir / "teddy.ply", m, teddy_texture());
    const std::vector<std::uint8_t> ply = read_bytes(dir / "teddy.ply");
    // Header: plain text up to "end_header\n".
    const std::string all(ply.begin(), ply.end());
    const std::size_t header_end = all.find("end_header\n");
    ASSERT_NE(header_end, std::string::npos);
    std::istringstream header(all.substr(0, header_end));
    std::string line, format;
    std::int64_t vertices = -1, faces = -1;
    std::vector<std::string> vertex_properties;
    bool in_vertex = false;
    while (std::getline(header, line)) {
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "format") words >> format;
        if (word == "element") {
            std::string name;
            words >> name;
            in_vertex = name == "vertex";
            (in_vertex ? vertices : faces) = [&] { std::int64_t c; words >> c; return c; }();
        }
        if (word == "property" && in_vertex) {
            std::string type, name;
            words >> type >> name;
            vertex_properties.push_back(type + " " + name);
        }
    }
    EXPECT_EQ(format, "binary_little_endian");
    EXPECT_EQ(vertices, m.stats().vertices);
    EXPECT_EQ(faces, m.stats().triangles);
    EXPECT_EQ(vertex_properties, (std::vector<std::string>{"float x", "float y", "float z", "float nx", "float ny",
                                                           "float nz", "uchar red", "uchar green", "uchar blue"}));
    const std::uint8_t* p = ply.data() + header_end + 11;
    ASSERT_EQ(static_cast<std::int64_t>(ply.size() - (header_end + 11)), vertices * 27 + faces * 13);
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    // Vertices come in grid order; all are used in the filled model, so vertex k is grid (k % columns, k / columns).
    ASSERT_EQ(vertices, static_cast<std::int64_t>(m.columns()) * m.rows());
    for (std::int64_t v = 0; v < vertices; ++v, p += 27) {
        const Vec3 q(get<float>(p), get<float>(p + 4), get<float>(p + 8));
        const Vec3 n(get<float>(p + 12), get<float>(p + 16), get<float>(p + 20));
        lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
        ASSERT_NEAR(n.norm(), 1.0, 1e-5);
        const int i = static_cast<int>(v % m.columns()), j = static_cast<int>(v / m.columns());
        ASSERT_NEAR((q - m.vertex_mm(i, j)).norm(), 0.0, 1e-4);
        for (int c = 0; c < 3; ++c) ASSERT_EQ(p[24 + c], teddy_texture()(i * m.step_px(), j * m.step_px(), c));
    }
    for (std::int64_t f = 0; f < faces; ++f, p += 13) {
        ASSERT_EQ(p[0], 3);
        for (int k = 0; k < 3; ++k) {
            const auto index = get<std::int32_t>(p + 1 + 4 * k);
            ASSERT_TRUE(index >= 0 && index < vertices);
        }
    }
    expect_requested_size(lo, hi, m);
}

TEST(ReliefExport, BadInputThrowsAndLeavesNoFile) {
    relief_test::ScratchDir dir;
    const ReliefModel& m = teddy_model();
    auto message = [&](auto&& write) {
        try {
            write();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message([&] { write_relief(dir / "teddy.xyz", m); }).find("teddy.xyz"), std::string::npos);
    EXPECT_NE(message([&] { write_relief(dir / "missing/teddy.glb", m); }).find("missing/teddy.glb"), std::string::npos);
    EXPECT_NE(message([&] { write_relief(dir / "empty.stl", ReliefModel()); }).find("empty"), std::string::npos);
    EXPECT_NE(message([&] { write_relief(dir / "thin.stl", m, {}, ExportOptions{0.0}); }).find("ExportOptions::base_mm"),
              std::string::npos);
    EXPECT_NE(message([&] { write_relief(dir / "teddy.obj", m, ImageU8(100, 20, 3)); }).find("aspect ratio"),
              std::string::npos);
    EXPECT_EQ(listing(dir), std::vector<std::string>{});
    // Case does not matter in the extension.
    EXPECT_EQ(format_from_path("A.GLB"), ReliefFormat::gltf);
}
