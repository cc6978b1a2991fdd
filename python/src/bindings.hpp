// What the pieces of the Python module share: each binds one layer into the module, and numpy views of
// C++ vectors keep their owner alive instead of copying.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

namespace gdcbf::python {

namespace py = pybind11;

void bind_tabular(py::module_& m);
void bind_neural(py::module_& m);
void bind_envs(py::module_& m);
void bind_certify(py::module_& m);

// A read-only numpy array over `values`, which live inside `owner` (a Python object holding the C++
// one): no copy, and the owner lives as long as the array does.
template <class T>
py::array_t<T> view_of(const std::vector<T>& values, py::handle owner) {
  py::array_t<T> array({py::ssize_t(values.size())}, {py::ssize_t(sizeof(T))}, values.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

// A new numpy array holding a copy of `values` (for results computed on the fly).
template <class T, class U = T>
py::array_t<U> copy_of(const std::vector<T>& values) {
  py::array_t<U> array(py::ssize_t(values.size()));
  auto out = array.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < values.size(); ++i) out(py::ssize_t(i)) = U(values[i]);
  return array;
}

}  // namespace gdcbf::python
