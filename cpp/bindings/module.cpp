// gbmpp._core: thin pybind11 layer over the Python-free engine in cpp/gbm.
#include <pybind11/pybind11.h>

#include "gbm/core/errors.hpp"

namespace py = pybind11;

void export_simulation(py::module_& m);
void export_io(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "gbmpp engine (C++17). Use the gbmpp package, not this module, directly.";
  // InputError derives from std::invalid_argument and so reaches Python as ValueError.
  py::register_exception<gbm::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
#ifdef GBM_HAVE_OPENMP
  m.attr("has_openmp") = true;
#else
  m.attr("has_openmp") = false;
#endif
  export_simulation(m);
  export_io(m);
}
