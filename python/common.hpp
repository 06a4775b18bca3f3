#pragma once
// What the binding's translation units share: file checks with the CLI's messages, and
// read-only numpy views.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ffr::python {

namespace py = pybind11;

/// The CLI's message, as FileNotFoundError when the file is missing, else ValueError.
[[noreturn]] inline void missing(const std::string& what, const std::string& path) {
  PyErr_SetString(PyExc_FileNotFoundError, ("cannot read " + what + " '" + path + "': no such file").c_str());
  throw py::error_already_set();
}

inline void require_file(const std::string& what, const std::string& path) {
  if (!path.empty() && !std::filesystem::exists(path)) missing(what, path);
}

/// A read-only array over memory that `owner` keeps alive: no copy.
template <class T>
py::array_t<T> view(std::span<const T> data, std::vector<py::ssize_t> shape, py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (std::size_t k = shape.size(); k-- > 0;) {
    strides[k] = stride;
    stride *= shape[k];
  }
  py::array_t<T> a(shape, strides, data.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// The policy part of the module (policy.cpp), kept apart so that only it compiles libtorch.
void bind_policy(py::module_& m);

}  // namespace ffr::python
