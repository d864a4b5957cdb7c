// What every binding file shares: numpy arrays over engine memory, copies of table columns,
// the conversion of small arguments. Bindings convert and forward; rules live in the core.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "gbm/core/errors.hpp"
#include "gbm/simulation.hpp"

namespace gbm_py {

namespace py = pybind11;

/// A float64 argument array, C-contiguous (converted once at the border).
using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A numpy array over engine memory; `owner` (the Python Simulation) keeps the memory alive.
template <class T>
py::array view(py::handle owner, T* data, std::vector<py::ssize_t> shape, bool writeable) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = sizeof(T);
  for (int k = static_cast<int>(shape.size()) - 1; k >= 0; --k) {
    strides[k] = s;
    s *= shape[k];
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  if (!writeable) a.attr("flags").attr("writeable") = false;
  return a;
}

/// A numpy copy of a table column.
template <class Vec>
py::array copy_of(const Vec& v) {
  using T = typename Vec::value_type;
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// A numpy copy of one member of every row of a vector of structs.
template <class Row, class Get>
py::array member_of(const std::vector<Row>& rows, Get get) {
  using T = std::decay_t<decltype(get(rows[0]))>;
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  T* out = a.mutable_data();
  for (std::size_t k = 0; k < rows.size(); ++k) out[k] = get(rows[k]);
  return a;
}

/// A (2,) array as a Vec2 (InputError names the field of any other shape).
inline gbm::Vec2 vec2(const DArray& a, const char* field) {
  if (a.ndim() != 1 || a.shape(0) != 2)
    gbm::fail_input(field, " must have shape (2,), got an array with ", a.ndim(), " dimensions");
  return gbm::Vec2(a.at(0), a.at(1));
}

/// A 1-D array of N values as a RealArray (InputError names the field of any other shape).
inline gbm::RealArray column(const DArray& a, const char* field, py::ssize_t n) {
  if (a.ndim() != 1 || a.shape(0) != n) gbm::fail_input(field, " must have shape (", n, ",)");
  gbm::RealArray out(n);
  for (py::ssize_t k = 0; k < n; ++k) out[k] = a.at(k);
  return out;
}

using SimulationClass = py::class_<gbm::Simulation>;

void export_particles(SimulationClass& c);
void export_walls(SimulationClass& c);
void export_links(SimulationClass& c);
void export_run(SimulationClass& c);
void export_models(py::module_& m);
void export_io(py::module_& m);
void export_build(py::module_& m);

}  // namespace gbm_py
