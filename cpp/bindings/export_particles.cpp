// Particles: adding and removing discs, per-disc setters, rows of tags, and the zero-copy
// numpy views of every per-particle array (one property per entry of gbm::visit_fields).
#include <pybind11/stl.h>

#include <deque>
#include <string>

#include "bind_util.hpp"

namespace gbm_py {

namespace {

using gbm::Index;
using gbm::Simulation;

gbm::Tag add_discs(Simulation& s, const DArray& pos, const DArray& radius, const DArray& density) {
  if (pos.ndim() != 2 || pos.shape(1) != 2) gbm::fail_input("positions must have shape (N, 2)");
  if (radius.ndim() != 1 || density.ndim() != 1)
    gbm::fail_input("radius and density must be 1-D arrays");
  const Index n = static_cast<Index>(pos.shape(0));
  if (radius.shape(0) != n || density.shape(0) != n)
    gbm::fail_input("positions (", n, " rows), radius (", radius.shape(0), ") and density (",
                    density.shape(0), ") must have the same length");
  gbm::Vec2Array p(n, 2);
  for (Index k = 0; k < n; ++k) p.row(k) = gbm::Vec2(pos.at(k, 0), pos.at(k, 1)).transpose();
  return s.add_discs(p, column(radius, "radius", n), column(density, "density", n));
}

void remove(Simulation& s, py::array_t<bool, py::array::c_style | py::array::forcecast> mask) {
  if (mask.ndim() != 1 || mask.shape(0) != s.particles().size())
    gbm::fail_input("remove mask must have shape (", s.particles().size(), ",)");
  std::vector<std::uint8_t> flags(mask.shape(0));
  for (py::ssize_t k = 0; k < mask.shape(0); ++k) flags[k] = mask.at(k) ? 1 : 0;
  s.remove_particles(flags);
}

void set_fixity(Simulation& s,
                py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> rows,
                int flags) {
  if (rows.ndim() != 1) gbm::fail_input("rows must be a 1-D array of particle rows");
  s.set_fixity(std::vector<std::int64_t>(rows.data(), rows.data() + rows.shape(0)), flags);
}

/// The numpy view of per-particle array number `index` of the field table; a writeable view
/// may change the state, so the forces are marked stale.
py::array field_view(py::handle self, int index) {
  Simulation& s = self.cast<Simulation&>();
  s.state.particles.views_exported = true;
  const py::ssize_t n = s.particles().size();
  py::array out;
  int k = 0;
  gbm::visit_fields(
      [&](const gbm::FieldInfo& info, auto& a) {
        if (k++ != index) return;
        if (info.writeable) s.invalidate_forces();
        std::vector<py::ssize_t> shape{n};
        if (a.cols() == 2) shape.push_back(2);
        out = view(self, a.data(), shape, info.writeable);
      },
      s.state.particles);
  return out;
}

}  // namespace

void export_particles(SimulationClass& c) {
  c.def("add_discs", &add_discs, py::arg("positions"), py::arg("radius"), py::arg("density"),
        "Append discs; returns the first new tag.");
  c.def("remove", &remove, py::arg("mask"));
  c.def(
      "set_radii",
      [](Simulation& s, const DArray& r) {
        s.set_radii(column(r, "radius", s.particles().size()));
      },
      py::arg("radius"));
  c.def(
      "set_density",
      [](Simulation& s, const DArray& d) {
        s.set_densities(column(d, "density", s.particles().size()));
      },
      py::arg("density"));
  c.def("set_fixity", &set_fixity, py::arg("rows"), py::arg("flags"));
  c.def("index_of", [](const Simulation& s, gbm::Tag t) { return s.particles().index_of(t); });
  c.def("rows_of", [](const Simulation& s, const std::vector<gbm::Tag>& tags) {
    std::vector<Index> rows(tags.size());
    for (std::size_t k = 0; k < tags.size(); ++k) rows[k] = s.particles().index_of(tags[k]);
    return copy_of(rows);
  });
  c.def_property_readonly("n_particles", [](const Simulation& s) { return s.particles().size(); });
  static std::deque<std::string> docs;  // pybind11 keeps the pointers: they live for good
  int index = 0;
  const gbm::ParticleState fields;
  gbm::visit_fields(
      [&c, &index](const gbm::FieldInfo& info, const auto&) {
        const int k = index++;
        docs.push_back(std::string(info.doc) +
                       (info.writeable ? " (writeable view)" : " (read-only view)"));
        c.def_property_readonly(
            info.name, [k](py::object self) { return field_view(self, k); }, docs.back().c_str());
      },
      fields);
}

}  // namespace gbm_py
