// What the compiled module was built from: the git commit of the source tree at configure time
// (cpp/bindings/CMakeLists.txt sets GBM_SOURCE_COMMIT; "-dirty" when it had uncommitted changes,
// "unknown" without git). Alone in this file so that a new commit recompiles only this file.
#include <pybind11/pybind11.h>

#include "bind_util.hpp"

#ifndef GBM_SOURCE_COMMIT
#define GBM_SOURCE_COMMIT "unknown"
#endif

void gbm_py::export_build(py::module_& m) { m.attr("source_commit") = GBM_SOURCE_COMMIT; }
