// Simulation: mutators, zero-copy state views, run, energies, walls and contact tables.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "gbm/core/errors.hpp"
#include "gbm/models/linear.hpp"
#include "gbm/simulation.hpp"

namespace py = pybind11;
using gbm::Index;
using gbm::Real;
using gbm::Simulation;

namespace {

using DArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A numpy array over engine memory; `owner` (the Python Simulation) keeps the memory alive.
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

Simulation& sim_of(py::handle h) { return h.cast<Simulation&>(); }

template <class Vec>
py::array copy_of(const Vec& v) {
  using T = typename Vec::value_type;
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

gbm::Vec2 vec2(const DArray& a, const char* field) {
  if (a.ndim() != 1 || a.shape(0) != 2)
    gbm::fail_input(field, " must have shape (2,), got an array with ", a.ndim(), " dimensions");
  return gbm::Vec2(a.at(0), a.at(1));
}

int wall_index(const Simulation& s, int w) {
  if (w < 0 || w >= static_cast<int>(s.walls.size()))
    throw py::index_error(gbm::concat("wall index ", w, " is out of range: the simulation has ",
                                      s.walls.size(), " walls"));
  return w;
}

// State array views: writing through them changes the engine state, so forces are marked stale.
template <class Getter>
void def_view(py::class_<Simulation>& c, const char* name, Getter get, bool writeable,
              const char* doc) {
  c.def_property_readonly(
      name,
      [get, writeable](py::object self) {
        Simulation& s = sim_of(self);
        s.particles.views_exported = true;
        if (writeable) s.invalidate_forces();
        return get(self, s, writeable);
      },
      doc);
}

}  // namespace

void export_simulation(py::module_& m) {
  py::class_<Simulation> c(m, "Simulation");
  c.def(py::init<>());

  c.def(
      "add_discs",
      [](Simulation& s, const DArray& pos, const DArray& radius, const DArray& density) {
        if (pos.ndim() != 2 || pos.shape(1) != 2)
          gbm::fail_input("positions must have shape (N, 2)");
        if (radius.ndim() != 1 || density.ndim() != 1)
          gbm::fail_input("radius and density must be 1-D arrays");
        const Index n = static_cast<Index>(pos.shape(0));
        if (radius.shape(0) != n || density.shape(0) != n)
          gbm::fail_input("positions (", n, " rows), radius (", radius.shape(0), ") and density (",
                          density.shape(0), ") must have the same length");
        gbm::Vec2Array p(n, 2);
        gbm::RealArray r(n), d(n);
        for (Index k = 0; k < n; ++k) {
          p(k, 0) = pos.at(k, 0);
          p(k, 1) = pos.at(k, 1);
          r[k] = radius.at(k);
          d[k] = density.at(k);
        }
        return s.add_discs(p, r, d);
      },
      py::arg("positions"), py::arg("radius"), py::arg("density"),
      "Append discs; returns the first new tag.");
  c.def(
      "remove",
      [](Simulation& s, py::array_t<bool, py::array::c_style | py::array::forcecast> mask) {
        if (mask.ndim() != 1 || mask.shape(0) != s.particles.size())
          gbm::fail_input("remove mask must have shape (", s.particles.size(), ",)");
        std::vector<std::uint8_t> flag(mask.shape(0));
        for (py::ssize_t k = 0; k < mask.shape(0); ++k) flag[k] = mask.at(k) ? 1 : 0;
        s.particles.remove(flag);
        s.invalidate_lists();
      },
      py::arg("mask"));
  c.def(
      "set_radii",
      [](Simulation& s, const DArray& r) {
        if (r.ndim() != 1 || r.shape(0) != s.particles.size())
          gbm::fail_input("radius must have shape (", s.particles.size(), ",)");
        for (py::ssize_t k = 0; k < r.shape(0); ++k)
          if (!(r.at(k) > 0.0) || !std::isfinite(r.at(k)))
            gbm::fail_input("radius[", k, "] = ", r.at(k),
                            " is not allowed: it must be finite and > 0");
        gbm::RealArray rr(r.shape(0));
        for (py::ssize_t k = 0; k < r.shape(0); ++k) rr[k] = r.at(k);
        gbm::ParticleState::check_masses(rr, s.particles.density, s.model.thickness);
        s.particles.radius = rr;
        s.particles.update_mass(s.model.thickness);
        s.invalidate_lists();
      },
      py::arg("radius"));
  c.def(
      "set_density",
      [](Simulation& s, const DArray& d) {
        if (d.ndim() != 1 || d.shape(0) != s.particles.size())
          gbm::fail_input("density must have shape (", s.particles.size(), ",)");
        for (py::ssize_t k = 0; k < d.shape(0); ++k)
          if (!(d.at(k) > 0.0) || !std::isfinite(d.at(k)))
            gbm::fail_input("density[", k, "] = ", d.at(k),
                            " is not allowed: it must be finite and > 0");
        gbm::RealArray dd(d.shape(0));
        for (py::ssize_t k = 0; k < d.shape(0); ++k) dd[k] = d.at(k);
        gbm::ParticleState::check_masses(s.particles.radius, dd, s.model.thickness);
        s.particles.density = dd;
        s.particles.update_mass(s.model.thickness);
        s.invalidate_lists();
      },
      py::arg("density"));
  c.def(
      "set_fixity",
      [](Simulation& s, py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> rows,
         int flags) {
        if (flags < 0 || flags > 7)
          gbm::fail_input("fixity flags = ", flags, " is not allowed: bits 1, 2, 4 (0..7)");
        if (rows.ndim() != 1) gbm::fail_input("rows must be a 1-D array of particle rows");
        for (py::ssize_t k = 0; k < rows.shape(0); ++k)
          if (rows.at(k) < 0 || rows.at(k) >= s.particles.size())
            throw py::index_error(gbm::concat("particle row ", rows.at(k), " is out of range 0..",
                                              s.particles.size() - 1));
        for (py::ssize_t k = 0; k < rows.shape(0); ++k)
          s.particles.fixity[rows.at(k)] = static_cast<std::uint8_t>(flags);
        s.invalidate_lists();
      },
      py::arg("rows"), py::arg("flags"));
  c.def("index_of", [](const Simulation& s, gbm::Tag t) { return s.particles.index_of(t); });

  c.def(
      "add_wall",
      [](Simulation& s, const DArray& point, const DArray& normal, const DArray& velocity,
         double fric) {
        return s.add_wall(vec2(point, "point"), vec2(normal, "normal"), vec2(velocity, "velocity"),
                          fric);
      },
      py::arg("point"), py::arg("normal"), py::arg("velocity"), py::arg("fric") = 0.0);
  c.def_property_readonly("n_walls", [](const Simulation& s) { return s.walls.size(); });
  c.def("set_wall_velocity", [](Simulation& s, int w, const DArray& v) {
    const gbm::Vec2 vel = vec2(v, "velocity");
    gbm::require_finite("wall velocity x", vel.x());
    gbm::require_finite("wall velocity y", vel.y());
    s.walls[wall_index(s, w)].velocity = vel;
  });
  c.def("set_wall_point", [](Simulation& s, int w, const DArray& p) {
    const gbm::Vec2 pt = vec2(p, "point");
    gbm::require_finite("wall point x", pt.x());
    gbm::require_finite("wall point y", pt.y());
    s.walls[wall_index(s, w)].point = pt;
    s.invalidate_lists();
  });
  c.def("wall_state", [](const Simulation& s, int w) {
    const gbm::Wall& wl = s.walls[wall_index(s, w)];
    py::dict d;
    d["point"] = py::make_tuple(wl.point.x(), wl.point.y());
    d["normal"] = py::make_tuple(wl.normal.x(), wl.normal.y());
    d["velocity"] = py::make_tuple(wl.velocity.x(), wl.velocity.y());
    d["force"] = py::make_tuple(wl.force.x(), wl.force.y());
    d["fric"] = wl.fric;
    d["contact_stiffness"] = wl.contact_stiffness;
    d["n_contacts"] = wl.n_active;
    d["servo"] = wl.servo;
    return d;
  });
  c.def(
      "set_wall_servo",
      [](Simulation& s, int w, bool on, double force, double vmax, double gain) {
        gbm::Wall& wl = s.walls[wall_index(s, w)];
        if (on) {
          gbm::require_finite("servo force", force);
          gbm::require_positive("servo vmax", vmax);
          if (!(gain > 0.0 && gain < 1.0))
            gbm::fail_input("servo gain = ", gain, " is not allowed: it must lie in (0, 1)");
        }
        wl.servo = on;
        wl.servo_force = force;
        wl.servo_vmax = vmax;
        wl.servo_gain = gain;
        if (!on) wl.velocity.setZero();
      },
      py::arg("wall"), py::arg("on"), py::arg("force") = 0.0, py::arg("vmax") = 1.0,
      py::arg("gain") = 0.5);
  c.def("clear_walls", &Simulation::clear_walls);
  c.def("force_ratio", &Simulation::force_ratio,
        "mean |unbalanced force| of free particles / mean |contact, bond, joint force|");
  c.def("wall_forces", [](const Simulation& s) {
    py::array_t<double> a({static_cast<py::ssize_t>(s.walls.size()), py::ssize_t{2}});
    auto r = a.mutable_unchecked<2>();
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      r(w, 0) = s.walls[w].force.x();
      r(w, 1) = s.walls[w].force.y();
    }
    return a;
  });

  c.def("set_linear_direct", [](Simulation& s, double kn, double ks, double fric) {
    gbm::LinearParams p;
    p.kn = kn;
    p.ks = ks;
    p.fric = fric;
    s.set_linear(p);
  });
  c.def("set_linear_deformability", [](Simulation& s, double emod, double kratio, double fric) {
    gbm::LinearParams p;
    p.deformability = true;
    p.emod = emod;
    p.kratio = kratio;
    p.fric = fric;
    s.set_linear(p);
  });
  c.def("linear_params", [](const Simulation& s) {
    const gbm::LinearParams& p = s.model.linear;
    py::dict d;
    d["deformability"] = p.deformability;
    d["kn"] = p.kn;
    d["ks"] = p.ks;
    d["emod"] = p.emod;
    d["kratio"] = p.kratio;
    d["fric"] = p.fric;
    return d;
  });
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
      [](Simulation& s, bool on) { s.model.track_energy = on; });
  c.def_property("num_threads", &Simulation::num_threads, &Simulation::set_num_threads);
  c.def("set_timestep", &Simulation::set_timestep, py::arg("dt"));
  c.def("timestep", &Simulation::timestep);
  c.def_property_readonly("user_timestep", [](const Simulation& s) { return s.model.timestep; });
  c.def("stability_limit", &Simulation::stability_limit);

  c.def("run", &Simulation::run, py::arg("n_steps"), py::call_guard<py::gil_scoped_release>());
  c.def("refresh", &Simulation::refresh);
  c.def("sort_spatially", &Simulation::sort_spatially);
  c.def("invalidate_forces", &Simulation::invalidate_forces);
  c.def_property_readonly("step", &Simulation::step);
  c.def_property_readonly("time", &Simulation::time);
  c.def_property_readonly("n_rebuilds", &Simulation::n_rebuilds);
  c.def_property_readonly("timestep_exceedances", &Simulation::timestep_exceedances);
  c.def_property_readonly("max_timestep_ratio", &Simulation::max_timestep_ratio);
  c.def_property_readonly("n_particles", [](const Simulation& s) { return s.particles.size(); });

  c.def("energy", [](const Simulation& s) {
    const gbm::Energy& e = s.energy();
    py::dict d;
    d["kinetic"] = e.kinetic;
    d["strain"] = e.strain;
    d["work_boundary"] = e.work_boundary;
    d["work_body"] = e.work_body;
    d["dissipated_damping"] = e.dissipated_damping;
    d["dissipated_friction"] = e.dissipated_friction;
    d["strain_bond"] = e.strain_bond;
    d["strain_joint"] = e.strain_joint;
    d["dissipated_bond"] = e.dissipated_bond;
    return d;
  });

  c.def("contacts", [](const Simulation& s) {
    const gbm::ContactTable& C = s.contacts();
    py::dict d;
    d["i"] = copy_of(C.i);
    d["j"] = copy_of(C.j);
    d["fn"] = copy_of(C.fn);
    d["fs"] = copy_of(C.fs);
    d["kn"] = copy_of(C.kn);
    d["ks"] = copy_of(C.ks);
    return d;
  });
  c.def("wall_contacts", [](const Simulation& s) {
    const gbm::WallContactTable& W = s.wall_contacts();
    py::dict d;
    d["particle"] = copy_of(W.p);
    d["wall"] = copy_of(W.w);
    d["fn"] = copy_of(W.fn);
    d["fs"] = copy_of(W.fs);
    return d;
  });

  auto n_of = [](const Simulation& s) { return static_cast<py::ssize_t>(s.particles.size()); };
  def_view(
      c, "positions",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.pos.data(), {n_of(s), 2}, w);
      },
      true, "(N, 2) m, centre positions (writeable view)");
  def_view(
      c, "velocities",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.vel.data(), {n_of(s), 2}, w);
      },
      true, "(N, 2) m/s, velocities at t - dt/2 (writeable view)");
  def_view(
      c, "forces",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.force.data(), {n_of(s), 2}, w);
      },
      false, "(N, 2) N, resultant forces at t (read-only view)");
  def_view(
      c, "rotations",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.rot.data(), {n_of(s)}, w);
      },
      true, "(N,) rad, rotation angles (writeable view)");
  def_view(
      c, "spins",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.spin.data(), {n_of(s)}, w);
      },
      true, "(N,) rad/s, angular velocities at t - dt/2 (writeable view)");
  def_view(
      c, "moments",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.moment.data(), {n_of(s)}, w);
      },
      false, "(N,) N m, resultant moments at t (read-only view)");
  def_view(
      c, "radii",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.radius.data(), {n_of(s)}, w);
      },
      false, "(N,) m, radii (read-only view; use set_radii)");
  def_view(
      c, "masses",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.mass.data(), {n_of(s)}, w);
      },
      false, "(N,) kg, masses (read-only view)");
  def_view(
      c, "densities",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.density.data(), {n_of(s)}, w);
      },
      false, "(N,) kg/m^3, densities (read-only view; use set_density)");
  def_view(
      c, "inertias",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.inertia.data(), {n_of(s)}, w);
      },
      false, "(N,) kg m^2, moments of inertia (read-only view)");
  def_view(
      c, "tags",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.tag.data(), {n_of(s)}, w);
      },
      false, "(N,) int64, stable particle tags (read-only view)");
  def_view(
      c, "grains",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.grain.data(), {n_of(s)}, w);
      },
      true, "(N,) int32, grain id, -1 for none (writeable view)");
  def_view(
      c, "minerals",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.mineral.data(), {n_of(s)}, w);
      },
      true, "(N,) int32, mineral id, -1 for none (writeable view)");
  def_view(
      c, "fixity",
      [n_of](py::handle self, Simulation& s, bool w) {
        return view(self, s.particles.fixity.data(), {n_of(s)}, w);
      },
      false, "(N,) uint8, bits 1: fix vx, 2: fix vy, 4: fix spin (read-only; use set_fixity)");

  c.def(
      "add_parallel_bonds",
      [](Simulation& s, std::vector<gbm::Tag> a, std::vector<gbm::Tag> b, std::vector<double> kn,
         std::vector<double> ks, std::vector<double> ten, std::vector<double> coh,
         std::vector<double> tan_fa, std::vector<double> rmul, std::vector<double> mcf) {
        const std::size_t n = a.size();
        for (const auto* v : {&kn, &ks, &ten, &coh, &tan_fa, &rmul, &mcf})
          if (v->size() != n)
            gbm::fail_input("every bond parameter array must have one value per bond (", n, ")");
        std::vector<gbm::BondParams> p(n);
        for (std::size_t k = 0; k < n; ++k) {
          p[k].kn = kn[k];
          p[k].ks = ks[k];
          p[k].ten = ten[k];
          p[k].coh = coh[k];
          p[k].tan_fa = tan_fa[k];
          p[k].mcf = mcf[k];
        }
        s.add_parallel_bonds(a, b, p, rmul);
      },
      py::arg("tags_a"), py::arg("tags_b"), py::arg("pb_kn"), py::arg("pb_ks"), py::arg("pb_ten"),
      py::arg("pb_coh"), py::arg("tan_pb_fa"), py::arg("pb_rmul"), py::arg("pb_mcf"));
  c.def(
      "add_smooth_joints",
      [](Simulation& s, std::vector<gbm::Tag> a, std::vector<gbm::Tag> b, std::vector<double> kn,
         std::vector<double> ks, std::vector<double> fric, std::vector<double> tan_da,
         std::vector<double> ten, std::vector<double> coh, std::vector<double> tan_fa,
         std::vector<double> rmul, DArray normals, std::vector<std::uint8_t> bonded) {
        const std::size_t n = a.size();
        for (const auto* v : {&kn, &ks, &fric, &tan_da, &ten, &coh, &tan_fa, &rmul})
          if (v->size() != n)
            gbm::fail_input("every joint parameter array must have one value per joint (", n, ")");
        if (normals.ndim() != 2 || normals.shape(1) != 2 ||
            static_cast<std::size_t>(normals.shape(0)) != n)
          gbm::fail_input("normals must have shape (", n, ", 2)");
        std::vector<gbm::JointParams> p(n);
        std::vector<gbm::Vec2> nrm(n);
        const auto nv = normals.unchecked<2>();
        for (std::size_t k = 0; k < n; ++k) {
          p[k].kn = kn[k];
          p[k].ks = ks[k];
          p[k].fric = fric[k];
          p[k].tan_da = tan_da[k];
          p[k].ten = ten[k];
          p[k].coh = coh[k];
          p[k].tan_fa = tan_fa[k];
          nrm[k] = gbm::Vec2(nv(k, 0), nv(k, 1));
        }
        s.add_smooth_joints(a, b, p, rmul, nrm, bonded);
      },
      py::arg("tags_a"), py::arg("tags_b"), py::arg("sj_kn"), py::arg("sj_ks"), py::arg("sj_fric"),
      py::arg("tan_sj_da"), py::arg("sj_ten"), py::arg("sj_coh"), py::arg("tan_sj_fa"),
      py::arg("sj_rmul"), py::arg("normals"), py::arg("bonded"));
  c.def("joints", [](const Simulation& s) {
    const gbm::JointTable& J = s.joints();
    const std::size_t n = static_cast<std::size_t>(J.size());
    std::vector<double> un(n), dil(n), fn(n), fs(n);
    std::vector<std::uint8_t> state(n);
    for (std::size_t q = 0; q < n; ++q) {
      un[q] = J.vars[q].un;
      dil[q] = J.vars[q].dil;
      fn[q] = J.vars[q].fn;
      fs[q] = J.vars[q].fs;
      state[q] = J.vars[q].state;
    }
    py::dict d;
    d["tag_a"] = copy_of(J.ta);
    d["tag_b"] = copy_of(J.tb);
    d["nx"] = copy_of(J.nx);
    d["ny"] = copy_of(J.ny);
    d["area"] = copy_of(J.area);
    d["un"] = copy_of(un);
    d["dilation"] = copy_of(dil);
    d["fn"] = copy_of(fn);
    d["fs"] = copy_of(fs);
    d["state"] = copy_of(state);
    d["slip"] = copy_of(J.slip);
    return d;
  });
  c.def("pairs_within_gap", [](Simulation& s, double gap) {
    std::vector<gbm::Tag> a, b;
    s.pairs_within_gap(gap, a, b);
    return py::make_tuple(copy_of(a), copy_of(b));
  });
  c.def("rows_of", [](const Simulation& s, std::vector<gbm::Tag> tags) {
    std::vector<Index> rows(tags.size());
    for (std::size_t k = 0; k < tags.size(); ++k) rows[k] = s.particles.index_of(tags[k]);
    return copy_of(rows);
  });
  c.def("bonds", [](const Simulation& s) {
    const gbm::BondTable& B = s.bonds();
    std::vector<double> area(B.size()), radius(B.size()), inertia(B.size());
    for (Index b = 0; b < B.size(); ++b) {
      area[b] = B.section[b].area;
      radius[b] = B.section[b].radius;
      inertia[b] = B.section[b].inertia;
    }
    py::dict d;
    d["tag_a"] = copy_of(B.ta);
    d["tag_b"] = copy_of(B.tb);
    d["fn"] = copy_of(B.fn);
    d["fs"] = copy_of(B.fs);
    d["moment"] = copy_of(B.m);
    d["state"] = copy_of(B.state);
    d["area"] = copy_of(area);
    d["radius"] = copy_of(radius);
    d["inertia"] = copy_of(inertia);
    return d;
  });
  c.def("cracks", [](const Simulation& s) {
    const auto& ev = s.cracks();
    const std::size_t n = ev.size();
    py::array_t<std::int64_t> step(n), ta(n), tb(n);
    py::array_t<double> time(n), x(n), y(n), angle(n), energy(n);
    py::array_t<std::uint8_t> family(n), mode(n);
    py::array_t<std::int32_t> ga(n), gb(n), ma(n), mb(n);
    for (std::size_t k = 0; k < n; ++k) {
      step.mutable_at(k) = ev[k].step;
      time.mutable_at(k) = ev[k].time;
      x.mutable_at(k) = ev[k].x;
      y.mutable_at(k) = ev[k].y;
      ta.mutable_at(k) = ev[k].tag_a;
      tb.mutable_at(k) = ev[k].tag_b;
      family.mutable_at(k) = ev[k].family;
      mode.mutable_at(k) = ev[k].mode;
      angle.mutable_at(k) = ev[k].angle;
      ga.mutable_at(k) = ev[k].grain_a;
      gb.mutable_at(k) = ev[k].grain_b;
      ma.mutable_at(k) = ev[k].mineral_a;
      mb.mutable_at(k) = ev[k].mineral_b;
      energy.mutable_at(k) = ev[k].energy;
    }
    py::dict d;
    d["step"] = step;
    d["time"] = time;
    d["x"] = x;
    d["y"] = y;
    d["tag_a"] = ta;
    d["tag_b"] = tb;
    d["family"] = family;
    d["mode"] = mode;
    d["angle"] = angle;
    d["grain_a"] = ga;
    d["grain_b"] = gb;
    d["mineral_a"] = ma;
    d["mineral_b"] = mb;
    d["energy"] = energy;
    return d;
  });

  m.def(
      "linear_single",
      [](double overlap, double shear_increment, double fs_old, double kn, double ks, double mu) {
        const gbm::LinearUpdate u =
            gbm::LinearEvaluator::single(overlap, shear_increment, fs_old, kn, ks, mu);
        py::dict d;
        d["fn"] = u.fn;
        d["fs"] = u.fs;
        d["slip"] = u.slip;
        d["dissipated"] = u.dissipated;
        return d;
      },
      py::arg("overlap"), py::arg("shear_increment"), py::arg("fs_old"), py::arg("kn"),
      py::arg("ks"), py::arg("mu"));
}
