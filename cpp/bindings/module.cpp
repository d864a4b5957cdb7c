// gbmpp._core: thin pybind11 layer over the Python-free engine in cpp/gbm. Each export_*
// function converts arguments, forwards to the engine and converts results; the rules live in
// the engine (InputError → ValueError, std::out_of_range → IndexError, SimulationError →
// gbmpp.SimulationError).
#include <pybind11/pybind11.h>

#include "bind_util.hpp"
#include "gbm/core/errors.hpp"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "gbmpp engine (C++17). Use the gbmpp package, not this module, directly.";
  py::register_exception<gbm::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
#ifdef GBM_HAVE_OPENMP
  m.attr("has_openmp") = true;
#else
  m.attr("has_openmp") = false;
#endif
  gbm_py::SimulationClass c(m, "Simulation");
  c.def(py::init<>());
  gbm_py::export_particles(c);
  gbm_py::export_walls(c);
  gbm_py::export_links(c);
  gbm_py::export_run(c);
  gbm_py::export_models(m);
  gbm_py::export_io(m);
  gbm_py::export_build(m);
}
