// HDF5 files: numpy arrays in, numpy arrays out (through gbm::io, the HDF5 C library).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "gbm/core/errors.hpp"
#include "gbm/io/hdf5_file.hpp"

namespace py = pybind11;

void export_io(py::module_& m) {
  m.def(
      "h5_write",
      [](const std::string& path, const py::dict& datasets, const py::dict& attributes) {
        gbm::io::FileContents c;
        for (auto item : datasets) {
          const auto name = item.first.cast<std::string>();
          py::array arr = py::array::ensure(item.second);
          if (!arr || arr.ndim() < 1 || arr.ndim() > 2)
            gbm::fail_input("dataset ", name, " must be a 1-D or 2-D numeric array");
          gbm::io::Dataset d;
          for (py::ssize_t k = 0; k < arr.ndim(); ++k)
            d.shape.push_back(static_cast<std::size_t>(arr.shape(k)));
          if (arr.dtype().kind() == 'i' || arr.dtype().kind() == 'u' || arr.dtype().kind() == 'b') {
            auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(arr);
            d.is_int = true;
            d.i64.assign(a.data(), a.data() + a.size());
          } else if (arr.dtype().kind() == 'f') {
            auto a = py::array_t<double, py::array::c_style | py::array::forcecast>(arr);
            d.f64.assign(a.data(), a.data() + a.size());
          } else {
            gbm::fail_input("dataset ", name, " must hold numbers");
          }
          c.datasets[name] = std::move(d);
        }
        for (auto item : attributes)
          c.attributes[item.first.cast<std::string>()] = item.second.cast<std::string>();
        py::gil_scoped_release release;
        gbm::io::write_file(path, c);
      },
      py::arg("path"), py::arg("datasets"), py::arg("attributes"),
      "Write datasets {'group/name': array} and root string attributes (atomically).");
  m.def(
      "h5_read",
      [](const std::string& path) {
        gbm::io::FileContents c;
        {
          py::gil_scoped_release release;
          c = gbm::io::read_file(path);
        }
        py::dict datasets, attributes;
        for (auto& [name, d] : c.datasets) {
          std::vector<py::ssize_t> shape(d.shape.begin(), d.shape.end());
          if (d.is_int) {
            py::array_t<std::int64_t> a(shape);
            std::copy(d.i64.begin(), d.i64.end(), a.mutable_data());
            datasets[py::str(name)] = a;
          } else {
            py::array_t<double> a(shape);
            std::copy(d.f64.begin(), d.f64.end(), a.mutable_data());
            datasets[py::str(name)] = a;
          }
        }
        for (auto& [k, v] : c.attributes) attributes[py::str(k)] = v;
        return py::make_tuple(datasets, attributes);
      },
      py::arg("path"), "Read every dataset and root string attribute: (datasets, attributes).");
}
