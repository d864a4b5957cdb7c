// numpy dicts <-> gbm::io::FileContents, shared by the HDF5 and checkpoint bindings.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "gbm/io/hdf5_file.hpp"

namespace gbm_py {

/// {'group/name': 1-D or 2-D numeric array}, {name: str} and {'group/name': {name: str}} ->
/// FileContents (InputError names a dataset that is not a numeric 1-D or 2-D array, or
/// attributes for a dataset that is not there).
gbm::io::FileContents to_contents(const pybind11::dict& datasets, const pybind11::dict& attributes,
                                  const pybind11::dict& dataset_attributes = pybind11::dict());

/// FileContents -> (datasets, attributes), with `per_dataset` also {'group/name': {name: str}};
/// datasets whose name starts with `skip` are left out (empty: none).
pybind11::tuple to_python(const gbm::io::FileContents& c, const std::string& skip = "",
                          bool per_dataset = false);

}  // namespace gbm_py
