#pragma once
// The Python module's shared parts: one bind_* function per concept (each in its own file), and
// the conversions between videt images and NumPy arrays.
//
// Out of the library, an image becomes an array without a copy: the Image moves into a capsule
// that is the array's base, so the array keeps its pixels alive on its own. Into the library, an
// array must be C-contiguous, of the dtype asked for (TypeError otherwise) and 2-D, or 3-D with
// 1 or 3 channels where colour is taken (ValueError otherwise); its pixels are copied into the
// Image the call reuses (videt::Image owns its storage).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "videt/image.hpp"

namespace videt::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_images(py::module_& m);
void bind_stereo(py::module_& m);
void bind_calibration(py::module_& m);
void bind_relief(py::module_& m);
void bind_haptics(py::module_& m);
void bind_eval(py::module_& m);
void bind_pipeline(py::module_& m);

template <typename T>
const char* dtype_name() {
    if constexpr (std::is_same_v<T, std::uint8_t>) return "uint8";
    else if constexpr (std::is_same_v<T, std::uint16_t>) return "uint16";
    else return "float32";
}

// `image` as an array of shape (height, width) or (height, width, channels), owning it.
template <typename T>
py::array_t<T> to_array(Image<T>&& image) {
    auto owner = std::make_unique<Image<T>>(std::move(image));
    std::vector<py::ssize_t> shape{owner->height(), owner->width()};
    if (owner->channels() > 1) shape.push_back(owner->channels());
    T* data = owner->data();
    py::capsule base(owner.get(), [](void* p) { delete static_cast<Image<T>*>(p); });
    owner.release();  // the capsule owns it now
    return py::array_t<T>(shape, data, base);
}

// `object` as an array of T that the library can read (the rules above); `name` names it in
// errors. colour: a (height, width, 3) or (height, width, 1) array is taken too.
template <typename T>
py::array_t<T> input_array(const py::handle& object, const char* name, bool colour) {
    if (!py::isinstance<py::array>(object))
        throw py::type_error(std::string(name) + ": must be a numpy.ndarray of " + dtype_name<T>() + ", not " +
                             std::string(py::str(py::type::of(object).attr("__name__"))));
    const auto array = py::reinterpret_borrow<py::array>(object);
    if (!py::isinstance<py::array_t<T>>(array))
        throw py::type_error(std::string(name) + ": must have dtype " + dtype_name<T>() + ", not " +
                             std::string(py::str(array.dtype())));
    const bool channels_ok = colour && array.ndim() == 3 && (array.shape(2) == 1 || array.shape(2) == 3);
    if (array.ndim() != 2 && !channels_ok)
        throw py::value_error(std::string(name) + ": must be a 2-D array (height, width)" +
                              (colour ? " or (height, width, 3)" : "") + ", not " + std::to_string(array.ndim()) + "-D");
    if (!(array.flags() & py::array::c_style))
        throw py::value_error(std::string(name) + ": must be C-contiguous (numpy.ascontiguousarray)");
    if (array.shape(0) > kMaxImageSide || array.shape(1) > kMaxImageSide)
        throw py::value_error(std::string(name) + ": larger than " + std::to_string(kMaxImageSide) + " px a side");
    return py::reinterpret_borrow<py::array_t<T>>(array);
}

// Copies a checked array's pixels into `image`, reusing its storage. Needs no GIL (the caller
// holds the array).
template <typename T>
void copy_into(const py::array_t<T>& array, Image<T>& image) {
    const int channels = array.ndim() == 3 ? static_cast<int>(array.shape(2)) : 1;
    image.resize(static_cast<int>(array.shape(1)), static_cast<int>(array.shape(0)), channels);
    if (image.size()) std::memcpy(image.data(), array.data(), image.size() * sizeof(T));
}

template <typename T>
Image<T> to_image(const py::handle& object, const char* name, bool colour) {
    Image<T> image;
    copy_into(input_array<T>(object, name, colour), image);
    return image;
}

// The module's `json` parse of a JSON text the library wrote (metrics) into Python objects.
inline py::object parse_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

}  // namespace videt::python
