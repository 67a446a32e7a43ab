// videt.ReliefModel: the bas-relief triangle model of a disparity map (mm), its grid as arrays,
// the surface queries, and every exporter (relief/export.hpp).
#include "relief.hpp"

#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <string>
#include <utility>

#include "videt/error.hpp"
#include "videt/relief/export.hpp"
#include "videt/relief/relief_input.hpp"

namespace videt::python {
namespace {

using relief::ReliefModel;
using relief::ReliefParams;

// The `videt relief` flags as keywords (dashes as underscores), into ReliefParams.
ReliefParams relief_params(int step, double width_mm, double height_mm, const std::string& map, double compression,
                           double focal_baseline, double depth_scale, double depth_range_mm,
                           const std::optional<std::pair<double, double>>& disparity_range, const std::string& invalid) {
    ReliefParams p;
    p.step_px = step;
    p.width_mm = width_mm;
    p.height_mm = height_mm;
    p.mapping.kind = relief::parse_height_map_kind(map);
    p.mapping.compression = compression;
    p.mapping.focal_baseline_px_mm = focal_baseline;
    p.mapping.depth_scale = depth_scale;
    p.mapping.depth_range_mm = depth_range_mm;
    if (disparity_range) {
        p.mapping.fixed_range = true;
        p.mapping.disparity_min_px = disparity_range->first;
        p.mapping.disparity_max_px = disparity_range->second;
    }
    if (invalid == "drop")
        p.invalid = relief::InvalidSamples::drop_cells;
    else if (invalid != "fill")
        throw ParameterError("--invalid", "'" + invalid + "' is not fill or drop");
    return p;
}

// Grid of per-vertex values (rows, columns), float32.
template <typename Value>
py::array_t<float> grid(const ReliefModel& m, Value value) {
    py::array_t<float> out({m.rows(), m.columns()});
    auto a = out.mutable_unchecked<2>();
    for (int j = 0; j < m.rows(); ++j)
        for (int i = 0; i < m.columns(); ++i) a(j, i) = value(i, j);
    return out;
}

py::array_t<double> vertices(const ReliefModel& m) {
    py::array_t<double> out({static_cast<py::ssize_t>(m.rows()) * m.columns(), py::ssize_t{3}});
    auto a = out.mutable_unchecked<2>();
    for (int j = 0; j < m.rows(); ++j)
        for (int i = 0; i < m.columns(); ++i) {
            const relief::Vec3 v = m.vertex_mm(i, j);
            const py::ssize_t k = static_cast<py::ssize_t>(j) * m.columns() + i;
            for (int c = 0; c < 3; ++c) a(k, c) = v[c];
        }
    return out;
}

// The valid triangles as rows of vertex indices (j · columns + i), counter-clockwise from +z, in
// the model's slot order (relief_model.hpp: 2c upper right half, 2c + 1 lower left half).
py::array_t<std::int32_t> triangles(const ReliefModel& m) {
    py::array_t<std::int32_t> out({static_cast<py::ssize_t>(m.stats().triangles), py::ssize_t{3}});
    auto a = out.mutable_unchecked<2>();
    py::ssize_t row = 0;
    const int cols = m.columns();
    for (int j = 0; j + 1 < m.rows(); ++j)
        for (int i = 0; i + 1 < cols; ++i) {
            if (!m.cell_valid(i, j)) continue;
            const std::int32_t tl = j * cols + i, tr = tl + 1, bl = tl + cols, br = bl + 1;
            const std::int32_t corners[2][3] = {{tl, br, tr}, {tl, bl, br}};
            for (const auto& t : corners) {
                for (int c = 0; c < 3; ++c) a(row, c) = t[c];
                ++row;
            }
        }
    return out;
}

py::dict stats_dict(const relief::ReliefStats& s) {
    using namespace pybind11::literals;
    return py::dict("columns"_a = s.columns, "rows"_a = s.rows, "samples"_a = s.samples,
                    "invalid_samples"_a = s.invalid_samples, "filled_samples"_a = s.filled_samples,
                    "dropped_cells"_a = s.dropped_cells, "vertices"_a = s.vertices, "triangles"_a = s.triangles);
}

py::tuple point(const relief::Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

py::dict export_model(const PyRelief& self, const std::string& path, const std::optional<py::array>& texture, double base_mm) {
    const ImageU8 image = texture ? to_image<std::uint8_t>(*texture, "texture", true) : ImageU8();
    relief::ExportOptions options;
    options.base_mm = base_mm;
    relief::ExportSummary s;
    {
        py::gil_scoped_release release;
        s = relief::write_relief(path, *self.model, image, options);
    }
    py::dict d;
    d["format"] = relief::to_string(s.format);
    d["files"] = s.files;
    d["vertices"] = s.vertices;
    d["triangles"] = s.triangles;
    d["bounds_mm"] = py::make_tuple(point(s.bounds.min_mm), point(s.bounds.max_mm));
    return d;
}

constexpr const char* kReliefDoc = R"(ReliefModel(disparity, *, step=1, width_mm=160, height_mm=30, map="linear", ...)

The bas-relief triangle model of a disparity map, in mm: what the haptic side touches and every
exporter writes. Frame: x right, y up, z toward the user; nearer = higher. The disparity (float32
(height, width), px; +inf, NaN or negative = invalid) is sampled every `step` px.

Keywords (the `videt relief` flags, dashes as underscores):
  step             grid step, px (>= 1)
  width_mm         model width, mm (y follows the map's aspect ratio)
  height_mm        relief height range, mm (farthest 0, nearest this)
  map              disparity to height: "linear", "depth" (linear in depth) or "compressed"
  compression      k of the compressed map ln(1 + k t) / ln(1 + k)
  focal_baseline   f x B, px*mm (with map="depth" and depth_scale: a metric relief)
  depth_scale      model mm per scene mm (1/20 for 1:20; 0: the heights fill height_mm)
  depth_range_mm   with depth_scale: scene depth kept behind the nearest point, mm (0: all)
  disparity_range  fixed (min, max) disparity range, px (default: the data's)
  invalid          "fill" (from the background side) or "drop" (their cells)

Arrays: heights and disparities (rows, columns), vertices (rows * columns, 3) float64 mm (vertex
(i, j) at row j * columns + i; z NaN where invalid), triangles (M, 3) int32 indices of the valid
triangles, counter-clockwise seen from +z.)";

}  // namespace

void bind_relief(py::module_& m) {
    const ReliefParams d;
    py::class_<PyRelief>(m, "ReliefModel", kReliefDoc)
        .def(py::init([](const py::array& disparity, int step, double width_mm, double height_mm, const std::string& map,
                         double compression, double focal_baseline, double depth_scale, double depth_range_mm,
                         const std::optional<std::pair<double, double>>& disparity_range, const std::string& invalid) {
                 const ReliefParams p = relief_params(step, width_mm, height_mm, map, compression, focal_baseline,
                                                      depth_scale, depth_range_mm, disparity_range, invalid);
                 const ImageF32 map_px = to_image<float>(disparity, "disparity", false);
                 py::gil_scoped_release release;
                 return PyRelief{std::make_shared<const ReliefModel>(ReliefModel::build(map_px, p))};
             }),
             py::arg("disparity"), py::kw_only(), py::arg("step") = d.step_px, py::arg("width_mm") = d.width_mm,
             py::arg("height_mm") = d.height_mm, py::arg("map") = "linear", py::arg("compression") = d.mapping.compression,
             py::arg("focal_baseline") = d.mapping.focal_baseline_px_mm, py::arg("depth_scale") = d.mapping.depth_scale,
             py::arg("depth_range_mm") = d.mapping.depth_range_mm, py::arg("disparity_range") = py::none(),
             py::arg("invalid") = "fill")
        .def_static(
            "load",
            [](const std::string& path, double disparity_scale, const std::optional<std::array<int, 4>>& crop_px, int step,
               double width_mm, double height_mm) {
                relief::ReliefInputOptions o;
                o.disparity_scale = disparity_scale;
                if (crop_px) {
                    o.crop = true;
                    o.crop_px = *crop_px;
                }
                o.params.step_px = step;
                o.params.width_mm = width_mm;
                o.params.height_mm = height_mm;
                py::gil_scoped_release release;
                return PyRelief{relief::load_relief_input(path, o)};
            },
            py::arg("path"), py::kw_only(), py::arg("disparity_scale") = 0.0, py::arg("crop_px") = py::none(),
            py::arg("step") = d.step_px, py::arg("width_mm") = d.width_mm, py::arg("height_mm") = d.height_mm,
            R"(A relief from a file, as `videt explore` reads its input: a disparity map (PFM; PNG/PNM with
disparity_scale), optionally cropped to crop_px = (x, y, width, height) px and built with step,
width_mm and height_mm, or a model saved by videt as PLY, OBJ or GLB.)")
        .def_property_readonly("heights", [](const PyRelief& s) {
            return grid(*s.model, [&](int i, int j) { return static_cast<float>(s.model->vertex_height_mm(i, j)); });
        }, "Height of each grid vertex, mm, float32 (rows, columns); NaN where dropped")
        .def_property_readonly("disparities", [](const PyRelief& s) {
            return grid(*s.model, [&](int i, int j) { return s.model->vertex_disparity_px(i, j); });
        }, "Sampled disparity of each grid vertex after filling, px, float32 (rows, columns); +inf where invalid")
        .def_property_readonly("vertices", [](const PyRelief& s) { return vertices(*s.model); },
                               "Every grid vertex (i, j) at row j * columns + i: x, y, z in mm, float64 (rows * columns, 3)")
        .def_property_readonly("triangles", [](const PyRelief& s) { return triangles(*s.model); },
                               "The valid triangles: vertex indices, int32 (triangles, 3), counter-clockwise from +z")
        .def_property_readonly("columns", [](const PyRelief& s) { return s.model->columns(); }, "Grid columns")
        .def_property_readonly("rows", [](const PyRelief& s) { return s.model->rows(); }, "Grid rows")
        .def_property_readonly("step", [](const PyRelief& s) { return s.model->step_px(); }, "Grid step, px")
        .def_property_readonly("spacing_mm", [](const PyRelief& s) { return s.model->spacing_mm(); },
                               "Distance between grid vertices, mm")
        .def_property_readonly("extent_mm", [](const PyRelief& s) {
            return py::make_tuple(s.model->extent_x_mm(), s.model->extent_y_mm());
        }, "(x, y) extent of the grid, mm")
        .def_property_readonly("bounds_mm", [](const PyRelief& s) {
            return py::make_tuple(point(s.model->bounds().min_mm), point(s.model->bounds().max_mm));
        }, "((x, y, z) min, (x, y, z) max) of the valid triangles' vertices, mm")
        .def_property_readonly("stats", [](const PyRelief& s) { return stats_dict(s.model->stats()); },
                               "What building did with the samples (counts)")
        .def_property_readonly("empty", [](const PyRelief& s) { return s.model->empty(); }, "No valid triangle")
        .def("height_at", [](const PyRelief& s, double x_mm, double y_mm) { return s.model->height_at(x_mm, y_mm); },
             py::arg("x_mm"), py::arg("y_mm"),
             "Height of the surface under (x, y) mm, mm; None outside the grid or over a dropped cell")
        .def("export", &export_model, py::arg("path"), py::arg("texture") = py::none(), py::arg("base_mm") = 3.0,
             R"(Writes the model in the format its extension names: .wrl (VRML97), .glb (glTF 2.0 binary),
.ply (binary PLY), .obj (+ .mtl) or .stl (a closed solid on a base base_mm thick). texture: the
left image (uint8, the map's aspect ratio) projected on the model. Each file is written under a
temporary name and renamed. Returns {format, files, vertices, triangles, bounds_mm}.)")
        .def("__repr__", [](const PyRelief& s) {
            return "videt.ReliefModel(" + std::to_string(s.model->columns()) + "x" + std::to_string(s.model->rows()) +
                   " vertices, " + std::to_string(s.model->stats().triangles) + " triangles)";
        });
}

}  // namespace videt::python
