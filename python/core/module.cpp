// talus._core: the compiled part of the Python package talus (docs/python.md). A thin layer: each
// function calls the library as the talus program calls it, and the package's Python modules
// (talus/running.py) give the documented API on top of it.
#include <pybind11/pybind11.h>

#include <exception>

#include "bindings.hpp"
#include "core/error.hpp"

namespace py = pybind11;

namespace {

// Sets the Python exception talus.errors.NAME with the C++ exception's text: the message the program
// prints after "talus: error: ".
void raise_as(const char* name, const char* what) {
  const py::object type = py::module_::import("talus.errors").attr(name);
  PyErr_SetString(type.ptr(), what);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "The compiled core of talus: running cases in-process (use the functions of the package talus).";
  m.attr("version") = TALUS_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const talus::InputError& e) {
      raise_as("InputError", e.what());
    } catch (const talus::RunError& e) {
      raise_as("RunError", e.what());
    }
  });
  talus::python::add_running(m);
  talus::python::add_simulation(m);
}
