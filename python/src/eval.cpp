// Middlebury scoring in Python (eval/middlebury.hpp, eval/scene.hpp): the bundled scenes'
// metadata and the bad-pixel rates of an estimate against ground truth, as `videt eval` scores.
#include <pybind11/stl.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "videt/error.hpp"
#include "videt/eval/middlebury.hpp"
#include "videt/eval/scene.hpp"

namespace videt::python {
namespace {

py::dict scene_dict(const eval::Scene& s) {
    py::dict d;
    d["name"] = s.name;
    d["folder"] = s.folder.string();
    d["gt_scale"] = s.gt_scale;
    d["max_disparity"] = s.max_disparity;
    d["left"] = s.left.string();
    d["right"] = s.right.string();
    d["ground_truth"] = s.ground_truth.string();
    d["masks"] = s.masks;
    return d;
}

py::dict percentages(const std::array<double, eval::kBadThresholdsPx.size()>& values) {
    py::dict d;
    char key[32];
    for (std::size_t k = 0; k < values.size(); ++k) {
        std::snprintf(key, sizeof key, "%g", eval::kBadThresholdsPx[k]);
        d[py::str(key)] = values[k];
    }
    return d;
}

py::dict evaluate(const py::array& estimate, const py::object& ground_truth, double gt_scale, const std::string& mask_dir) {
    const ImageF32 e = to_image<float>(estimate, "estimate", false);
    eval::GroundTruth gt;
    if (py::isinstance<py::array>(ground_truth)) {
        gt = eval::make_ground_truth(to_image<float>(ground_truth, "ground_truth", false), "ground_truth", {});
    } else {
        const std::string path = ground_truth.cast<std::string>();
        if (std::filesystem::is_directory(path)) {
            gt = eval::load_ground_truth(eval::read_scene(path));
        } else {
            if (!(gt_scale > 0.0)) throw ParameterError("--gt-scale", "a ground-truth file needs gt_scale > 0 (its value per px of disparity)");
            gt = eval::load_ground_truth(path, gt_scale, mask_dir);
        }
    }
    std::vector<eval::RegionMetrics> scores;
    {
        py::gil_scoped_release release;
        scores = eval::evaluate_disparity(e, gt, "estimate");
    }
    py::dict regions;
    for (const eval::RegionMetrics& r : scores) {
        py::dict d;
        d["scored_pixels"] = r.scored_pixels;
        d["valid_pixels"] = r.valid_pixels;
        d["bad_percent"] = percentages(r.bad_percent);
        d["bad_valid_percent"] = percentages(r.bad_valid_percent);
        d["density_percent"] = r.density_percent;
        d["mae_px"] = r.mean_abs_error_px;
        d["rms_px"] = r.rms_error_px;
        regions[py::str(r.region)] = d;
    }
    return regions;
}

}  // namespace

void bind_eval(py::module_& m) {
    m.def(
        "read_scene", [](const std::string& folder) { return scene_dict(eval::read_scene(folder)); }, py::arg("folder"),
        R"(A Middlebury scene folder (data/stereo/<scene>/): its scene.json and files, as a dict
{name, folder, gt_scale, max_disparity, left, right, ground_truth, masks}.)");
    m.def("evaluate", &evaluate, py::arg("estimate"), py::arg("ground_truth"), py::kw_only(), py::arg("gt_scale") = 0.0,
          py::arg("masks") = "",
          R"(Scores a disparity estimate (float32 (height, width), px; +inf or NaN: no estimate, counted bad)
against ground truth, as `videt eval` does: a scene folder (its gt.png and masks), a ground-truth
file (8-bit, value / gt_scale px, 0 = unknown; masks all/nonocc/disc.png from the folder masks), or a
float32 array of px (+inf = unknown; the region "all" only).

Returns {region: {scored_pixels, valid_pixels, bad_percent, bad_valid_percent, density_percent,
mae_px, rms_px}} for the regions "all", "nonocc" and "disc" there are — the "regions" of
`videt eval --json` — with bad_percent and bad_valid_percent as {"0.5": %, "1": %, "2": %, "4": %}
(bad: |d - d_gt| above that many px, or no estimate).)");
}

}  // namespace videt::python
