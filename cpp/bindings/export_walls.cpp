// Walls: straight walls with prescribed or servo-controlled velocity, their forces and their
// contacts.
#include "bind_util.hpp"

namespace gbm_py {

namespace {

using gbm::Simulation;

py::dict wall_state(const Simulation& s, int index) {
  const gbm::Wall& w = s.wall(index);
  py::dict d;
  d["point"] = py::make_tuple(w.point.x(), w.point.y());
  d["normal"] = py::make_tuple(w.normal.x(), w.normal.y());
  d["velocity"] = py::make_tuple(w.velocity.x(), w.velocity.y());
  d["force"] = py::make_tuple(w.force.x(), w.force.y());
  d["fric"] = w.fric;
  d["contact_stiffness"] = w.contact_stiffness;
  d["n_active"] = w.n_active;
  d["servo"] = w.servo;
  return d;
}

py::array wall_forces(const Simulation& s) {
  const auto& walls = s.walls();
  py::array_t<double> a({static_cast<py::ssize_t>(walls.size()), py::ssize_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    r(w, 0) = walls[w].force.x();
    r(w, 1) = walls[w].force.y();
  }
  return a;
}

py::dict wall_contacts(const Simulation& s) {
  const gbm::WallContactTable& W = s.wall_contacts();
  py::dict d;
  d["particle"] = copy_of(W.particle);
  d["wall"] = copy_of(W.wall);
  d["fn"] = copy_of(W.fn);
  d["fs"] = copy_of(W.fs);
  return d;
}

}  // namespace

void export_walls(SimulationClass& c) {
  c.def(
      "add_wall",
      [](Simulation& s, const DArray& point, const DArray& normal, const DArray& velocity,
         double fric) {
        return s.add_wall(vec2(point, "point"), vec2(normal, "normal"), vec2(velocity, "velocity"),
                          fric);
      },
      py::arg("point"), py::arg("normal"), py::arg("velocity"), py::arg("fric") = 0.0);
  c.def_property_readonly("n_walls", [](const Simulation& s) { return s.walls().size(); });
  c.def("set_wall_velocity",
        [](Simulation& s, int w, const DArray& v) { s.set_wall_velocity(w, vec2(v, "velocity")); });
  c.def("set_wall_point",
        [](Simulation& s, int w, const DArray& p) { s.set_wall_point(w, vec2(p, "point")); });
  c.def("wall_state", &wall_state);
  c.def("set_wall_servo", &Simulation::set_wall_servo, py::arg("wall"), py::arg("on"),
        py::arg("force") = 0.0, py::arg("vmax") = 1.0, py::arg("gain") = 0.5);
  c.def("clear_walls", &Simulation::clear_walls);
  c.def("wall_forces", &wall_forces);
  c.def("wall_contacts", &wall_contacts);
}

}  // namespace gbm_py
