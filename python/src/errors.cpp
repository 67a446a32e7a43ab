// videt's exceptions in Python: videt.Error (a RuntimeError) for every videt::Error, and
// videt.ParameterError (an Error and a ValueError) for a videt::ParameterError, its message the
// line the `videt` command prints after "videt: error: ", the parameter named by its flag.
#include <Python.h>

#include <string>

#include "bindings.hpp"
#include "parameter_flags.hpp"
#include "videt/error.hpp"

namespace videt::python {
namespace {

PyObject* g_error = nullptr;            // videt.Error; the module keeps a reference
PyObject* g_parameter_error = nullptr;  // videt.ParameterError

// "--lr-tolerance" → "lr_tolerance": the keyword the Python API names a setting by.
std::string keyword_of(const std::string& flag) {
    std::string name = flag.rfind("--", 0) == 0 ? flag.substr(2) : flag;
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
}

void set_parameter_error(const ParameterError& e) {
    const std::string flag = cli::flag_for(e.parameter());
    const std::string message = flag + ": " + e.problem();
    py::object exception = py::reinterpret_steal<py::object>(PyObject_CallFunction(g_parameter_error, "s", message.c_str()));
    if (!exception) return;  // (the call's own error stays set)
    exception.attr("parameter") = e.parameter();
    exception.attr("keyword") = keyword_of(flag);
    exception.attr("problem") = e.problem();
    PyErr_SetObject(g_parameter_error, exception.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
    g_error = PyErr_NewExceptionWithDoc(
        "videt.Error",
        "Bad input or a bad parameter: the message is one line naming the file or parameter and the problem,\n"
        "as the videt command prints it.",
        PyExc_RuntimeError, nullptr);
    const py::tuple bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
    g_parameter_error = PyErr_NewExceptionWithDoc(
        "videt.ParameterError",
        "A parameter out of range. Its message names the parameter by the videt command's flag\n"
        "(\"--window: must be odd ...\"); attributes: parameter (the library's name, StereoParams::window),\n"
        "keyword (the Python keyword, window) and problem (the text after the name).",
        bases.ptr(), nullptr);
    m.add_object("Error", py::handle(g_error));
    m.add_object("ParameterError", py::handle(g_parameter_error));
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ParameterError& e) {
            set_parameter_error(e);
        } catch (const Error& e) {
            PyErr_SetString(g_error, e.what());
        }
    });
}

}  // namespace videt::python
