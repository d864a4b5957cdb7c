// The simulation's parameters, its clock and its run; the energy bookkeeping.
#include <algorithm>

#include "bind_util.hpp"

namespace gbm_py {

namespace {

using gbm::Simulation;

void set_linear_direct(Simulation& s, double kn, double ks, double fric) {
  gbm::LinearParams p;
  p.kn = kn;
  p.ks = ks;
  p.fric = fric;
  s.set_linear(p);
}

void set_linear_deformability(Simulation& s, double emod, double kratio, double fric) {
  gbm::LinearParams p;
  p.deformability = true;
  p.emod = emod;
  p.kratio = kratio;
  p.fric = fric;
  s.set_linear(p);
}

py::dict linear_params(const Simulation& s) {
  const gbm::LinearParams& p = s.model.linear;
  py::dict d;
  d["deformability"] = p.deformability;
  d["kn"] = p.kn;
  d["ks"] = p.ks;
  d["emod"] = p.emod;
  d["kratio"] = p.kratio;
  d["fric"] = p.fric;
  return d;
}

py::dict energy(const Simulation& s) {
  py::dict d;
  gbm::visit_energy([&d](const char* name, const gbm::Real& v) { d[name] = v; }, s.energy());
  return d;
}

/// The model's parameters as properties (the setters validate).
void export_parameters(SimulationClass& c) {
  c.def("set_linear_direct", &set_linear_direct);
  c.def("set_linear_deformability", &set_linear_deformability);
  c.def("linear_params", &linear_params);
  c.def_property(
      "damping", [](const Simulation& s) { return s.model.damping; }, &Simulation::set_damping);
  c.def_property(
      "gravity",
      [](const Simulation& s) { return py::make_tuple(s.model.gravity.x(), s.model.gravity.y()); },
      [](Simulation& s, const DArray& g) { s.set_gravity(vec2(g, "gravity")); });
  c.def_property(
      "thickness", [](const Simulation& s) { return s.model.thickness; },
      &Simulation::set_thickness);
  c.def_property("skin", &Simulation::skin, &Simulation::set_skin);
  c.def_property(
      "safety", [](const Simulation& s) { return s.model.safety; }, &Simulation::set_safety);
  c.def_property(
      "track_energy", [](const Simulation& s) { return s.model.track_energy; },
      &Simulation::set_track_energy);
  c.def_property("num_threads", &Simulation::num_threads, &Simulation::set_num_threads);
}

}  // namespace

void export_run(SimulationClass& c) {
  export_parameters(c);
  c.def("set_timestep", &Simulation::set_timestep, py::arg("dt"));
  c.def("timestep", &Simulation::timestep);
  c.def_property_readonly("user_timestep", [](const Simulation& s) { return s.model.timestep; });
  c.def("stability_limit", &Simulation::stability_limit);
  c.def("unit_mass_stiffness", [](Simulation& s) {
    const std::vector<double> rows = s.unit_mass_stiffness();
    const py::ssize_t n = static_cast<py::ssize_t>(rows.size() / 3);
    py::array_t<double> out({n, static_cast<py::ssize_t>(3)});
    std::copy(rows.begin(), rows.end(), out.mutable_data());
    return out;
  });
  c.def("run", &Simulation::run, py::arg("n_steps"), py::call_guard<py::gil_scoped_release>());
  c.def("minimize", &Simulation::minimize, py::arg("force_ratio_tol"), py::arg("max_steps"),
        py::arg("check_every"), py::call_guard<py::gil_scoped_release>());
  c.def("refresh", &Simulation::refresh);
  c.def("sort_spatially", &Simulation::sort_spatially);
  c.def("invalidate_forces", &Simulation::invalidate_forces);
  c.def("force_ratio", &Simulation::force_ratio,
        "mean |unbalanced force| of free particles / mean |contact, bond, joint force|");
  c.def_property_readonly("step", &Simulation::step);
  c.def_property_readonly("time", &Simulation::time);
  c.def_property_readonly("n_rebuilds", &Simulation::n_rebuilds);
  c.def_property_readonly("timestep_exceedances", &Simulation::timestep_exceedances);
  c.def_property_readonly("max_timestep_ratio", &Simulation::max_timestep_ratio);
  c.def("energy", &energy);
}

}  // namespace gbm_py
