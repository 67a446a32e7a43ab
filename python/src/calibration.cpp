// videt.Rectifier: a calibrated pair's undistortion and rectification (CALIB.json from
// `videt calibrate`), and depth from the rectified disparity.
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/calibration/rectify.hpp"

namespace videt::python {
namespace {

class PyRectifier {
public:
    explicit PyRectifier(const std::string& path)
        : path_(path), calibration_(calibration::read_calibration(path)),
          rectifier_(std::make_unique<calibration::StereoRectifier>(calibration_, path)) {}

    py::tuple rectify(const py::array& left, const py::array& right) const {
        const ImageU8 raw_left = to_image<std::uint8_t>(left, "left", true);
        const ImageU8 raw_right = to_image<std::uint8_t>(right, "right", true);
        ImageU8 out_left, out_right;
        {
            py::gil_scoped_release release;  // (rectify() is const and thread-safe)
            rectifier_->rectify(raw_left, raw_right, out_left, out_right);
        }
        return py::make_tuple(to_array(std::move(out_left)), to_array(std::move(out_right)));
    }

    py::array_t<float> depth(const py::array& disparity) const {
        const ImageF32 d = to_image<float>(disparity, "disparity", false);
        ImageF32 z;
        calibration::depth_from_disparity(d, calibration_, z);
        return to_array(std::move(z));
    }

    const std::string& path() const { return path_; }
    const calibration::StereoCalibration& calibration() const { return calibration_; }
    const calibration::StereoRectifier& rectifier() const { return *rectifier_; }

private:
    std::string path_;
    calibration::StereoCalibration calibration_;
    std::unique_ptr<calibration::StereoRectifier> rectifier_;
};

}  // namespace

void bind_calibration(py::module_& m) {
    py::class_<PyRectifier>(m, "Rectifier", R"(Rectifier(calibration)

The undistortion and rectification of a calibrated stereo pair, from the CALIB.json that
`videt calibrate` writes (the maps OpenCV's initUndistortRectifyMap computes, applied by a
fixed-point bilinear remap: the same pixels as `videt stereo --calibration`). Raises videt.Error
naming the file and the key on a calibration it cannot use.)")
        .def(py::init<const std::string&>(), py::arg("calibration"))
        .def("rectify", &PyRectifier::rectify, py::arg("left"), py::arg("right"),
             R"(Rectifies a raw pair, uint8 (height, width) or (height, width, 3) each, of the calibrated size.
Returns (left, right) rectified, as many channels as given. The GIL is released meanwhile.)")
        .def("depth", &PyRectifier::depth, py::arg("disparity"),
             R"(Depth in mm of each pixel of a rectified left-referenced disparity map (float32, px):
Z = f*B / (d - disparity_offset_px); +inf where d is not finite or not beyond the offset.)")
        .def(
            "max_disparity_for_depth",
            [](const PyRectifier& self, double nearest_mm) {
                return self.calibration().max_disparity_for_depth(nearest_mm, "nearest_mm");
            },
            py::arg("nearest_mm"),
            "The StereoMatcher max_disparity that searches down to depth nearest_mm (mm), as --nearest-mm sets it")
        .def_property_readonly("width", [](const PyRectifier& self) { return self.rectifier().width(); },
                               "Rectified view width, px")
        .def_property_readonly("height", [](const PyRectifier& self) { return self.rectifier().height(); },
                               "Rectified view height, px")
        .def_property_readonly("focal_px", [](const PyRectifier& self) { return self.calibration().focal_px(); },
                               "Focal length of the rectified pair, px")
        .def_property_readonly("baseline_mm", [](const PyRectifier& self) { return self.calibration().baseline_mm(); },
                               "Baseline, mm")
        .def_property_readonly("focal_baseline_px_mm",
                               [](const PyRectifier& self) { return self.calibration().focal_baseline_px_mm(); },
                               "f*B, px*mm (the relief's focal_baseline)")
        .def_property_readonly("disparity_offset_px",
                               [](const PyRectifier& self) { return self.calibration().disparity_offset_px(); },
                               "Disparity of a point at infinity, px")
        .def_property_readonly("rms_px", [](const PyRectifier& self) { return self.calibration().rms_px; },
                               "Stereo RMS reprojection error of the calibration, px")
        .def_property_readonly("path", &PyRectifier::path, "The calibration file");
}

}  // namespace videt::python
