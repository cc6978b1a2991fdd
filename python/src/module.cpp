// The compiled part of the gdcbf Python package (python/gdcbf/__init__.py re-exports it). gdcbf's one
// exception type for bad input becomes gdcbf.InputError (a ValueError) with the same one-line message
// the command line prints, so a malformed file raises instead of crashing the interpreter.
#include "bindings.hpp"

#include "gdcbf/core/input_error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_gdcbf, m) {
  m.doc() = "gdcbf: persistent-safety-set guided offline safe RL (C++ core)";
  py::register_exception<gdcbf::InputError>(m, "InputError", PyExc_ValueError);
  gdcbf::python::bind_tabular(m);
  gdcbf::python::bind_neural(m);
  gdcbf::python::bind_envs(m);
  gdcbf::python::bind_certify(m);
}
