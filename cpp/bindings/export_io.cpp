// HDF5 files: numpy arrays in, numpy arrays out (through gbm::io, the HDF5 C library); engine
// checkpoints (the whole Simulation state plus the caller's datasets, in one atomic file).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.hpp"
#include "contents.hpp"
#include "gbm/core/errors.hpp"
#include "gbm/core/free_heap.hpp"
#include "gbm/io/hdf5_file.hpp"
#include "gbm/simulation.hpp"

namespace py = pybind11;

namespace {
// engine datasets live under this group of a checkpoint file
const char* const kEnginePrefix = "engine/";
}  // namespace

namespace gbm_py {

gbm::io::FileContents to_contents(const py::dict& datasets, const py::dict& attributes,
                                  const py::dict& dataset_attributes) {
  gbm::io::FileContents c;
  for (auto item : datasets) {
    const auto name = item.first.cast<std::string>();
    py::array arr = py::array::ensure(item.second);
    if (!arr || arr.ndim() < 1 || arr.ndim() > 2)
      gbm::fail_input("dataset ", name, " must be a 1-D or 2-D numeric array");
    gbm::io::Dataset d;
    for (py::ssize_t k = 0; k < arr.ndim(); ++k)
      d.shape.push_back(static_cast<std::size_t>(arr.shape(k)));
    const char kind = arr.dtype().kind();
    if (kind == 'i' || kind == 'u' || kind == 'b') {
      auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(arr);
      d.is_int = true;
      d.i64.assign(a.data(), a.data() + a.size());
    } else if (kind == 'f') {
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>(arr);
      d.f64.assign(a.data(), a.data() + a.size());
    } else {
      gbm::fail_input("dataset ", name, " must hold numbers");
    }
    c.datasets[name] = std::move(d);
  }
  for (auto item : attributes)
    c.attributes[item.first.cast<std::string>()] = item.second.cast<std::string>();
  for (auto item : dataset_attributes) {
    const auto name = item.first.cast<std::string>();
    const auto found = c.datasets.find(name);
    if (found == c.datasets.end())
      gbm::fail_input("dataset_attributes names ", name, ", which is not among the datasets");
    for (auto a : item.second.cast<py::dict>())
      found->second.attributes[a.first.cast<std::string>()] = a.second.cast<std::string>();
  }
  return c;
}

py::tuple to_python(const gbm::io::FileContents& c, const std::string& skip, bool per_dataset) {
  py::dict datasets, attributes, dataset_attributes;
  for (auto& [name, d] : c.datasets) {
    if (!skip.empty() && name.compare(0, skip.size(), skip) == 0) continue;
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
  if (!per_dataset) return py::make_tuple(datasets, attributes);
  for (auto& [name, d] : c.datasets) {
    if (d.attributes.empty() || (!skip.empty() && name.compare(0, skip.size(), skip) == 0))
      continue;
    py::dict a;
    for (auto& [k, v] : d.attributes) a[py::str(k)] = v;
    dataset_attributes[py::str(name)] = a;
  }
  return py::make_tuple(datasets, attributes, dataset_attributes);
}

}  // namespace gbm_py

void gbm_py::export_io(py::module_& m) {
  m.def(
      "h5_write",
      [](const std::string& path, const py::dict& datasets, const py::dict& attributes,
         const py::dict& dataset_attributes) {
        const gbm::io::FileContents c =
            gbm_py::to_contents(datasets, attributes, dataset_attributes);
        py::gil_scoped_release release;
        gbm::io::write_file(path, c);
      },
      py::arg("path"), py::arg("datasets"), py::arg("attributes"),
      py::arg("dataset_attributes") = py::dict(),
      "Write datasets {'group/name': array}, root string attributes and string attributes per "
      "dataset {'group/name': {name: str}} (atomically).");
  m.def("release_free_heap", &gbm::release_free_heap,
        "Give the heap's free pages back to the system (glibc malloc_trim; elsewhere nothing).");
  m.def(
      "h5_read",
      [](const std::string& path) {
        gbm::io::FileContents c;
        {
          py::gil_scoped_release release;
          c = gbm::io::read_file(path);
        }
        return gbm_py::to_python(c, "", true);
      },
      py::arg("path"),
      "Read every dataset, root string attribute and dataset attribute: (datasets, attributes, "
      "dataset_attributes).");
  m.def(
      "checkpoint_write",
      [](const std::string& path, const gbm::Simulation& sim, const py::dict& datasets,
         const py::dict& attributes) {
        gbm::io::FileContents c = gbm_py::to_contents(datasets, attributes);
        for (const auto& [name, d] : c.datasets)
          if (name.compare(0, 7, kEnginePrefix) == 0)
            gbm::fail_input("dataset ", name, ": the group engine/ is the engine's own");
        sim.save_state(c, kEnginePrefix);
        py::gil_scoped_release release;
        gbm::io::write_file(path, c);
      },
      py::arg("path"), py::arg("sim"), py::arg("datasets"), py::arg("attributes"),
      "Write the engine state of `sim` (group engine/) with the caller's datasets and "
      "attributes, atomically (temporary file, then rename).");
  m.def(
      "checkpoint_read",
      [](const std::string& path, gbm::Simulation& sim) {
        gbm::io::FileContents c;
        {
          py::gil_scoped_release release;
          c = gbm::io::read_file(path);
        }
        sim.load_state(c, kEnginePrefix);
        return gbm_py::to_python(c, kEnginePrefix);
      },
      py::arg("path"), py::arg("sim"),
      "Restore `sim` from a checkpoint; returns the caller's (datasets, attributes). A damaged "
      "file raises ValueError naming it and leaves `sim` unchanged.");
}
