// The extension `videt._videt`: the videt library in Python with NumPy (docs/python.md).
#include "bindings.hpp"

PYBIND11_MODULE(_videt, m) {
    m.doc() = R"(videt: stereo camera -> depth -> bas-relief -> haptic exploration, in Python with NumPy.

Images are NumPy arrays (uint8/uint16 pixels, float32 maps in px or mm); what the library makes is
handed over without a copy. Errors are videt.Error (a RuntimeError) and videt.ParameterError (an
Error and a ValueError) with the `videt` command's one-line messages.

  read_image, write_image, read_pfm, write_pfm, read_disparity, to_gray   images and maps
  StereoMatcher                                                          the Videt Stereo Algorithm
  Rectifier                                                              a calibrated pair's rectification
  ReliefModel                                                            the bas-relief model and its exporters
  explore                                                                a simulated haptic exploration
  read_scene, evaluate                                                   Middlebury scoring
  run, LiveSession                                                       a live session with per-frame callbacks)";
    videt::python::bind_errors(m);
    videt::python::bind_images(m);
    videt::python::bind_stereo(m);
    videt::python::bind_calibration(m);
    videt::python::bind_relief(m);
    videt::python::bind_haptics(m);
    videt::python::bind_eval(m);
    videt::python::bind_pipeline(m);
}
