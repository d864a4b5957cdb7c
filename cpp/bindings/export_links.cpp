// Links and contacts: installing parallel bonds, smooth joints and flat joints, their tables, the
// contact table and the crack log, as numpy columns.
#include <pybind11/stl.h>

#include "bind_util.hpp"

namespace gbm_py {

namespace {

using gbm::Real;
using gbm::Simulation;
using gbm::Tag;
using Column = std::vector<double>;

/// Every per-link parameter array has one value per link.
void require_lengths(std::size_t n, std::initializer_list<const Column*> columns,
                     const char* what) {
  for (const Column* v : columns)
    if (v->size() != n)
      gbm::fail_input("every ", what, " parameter array must have one value per ", what, " (", n,
                      ")");
}

void add_parallel_bonds(Simulation& s, const std::vector<Tag>& a, const std::vector<Tag>& b,
                        const Column& kn, const Column& ks, const Column& ten, const Column& coh,
                        const Column& tan_fa, const Column& rmul, const Column& mcf) {
  const std::size_t n = a.size();
  require_lengths(n, {&kn, &ks, &ten, &coh, &tan_fa, &rmul, &mcf}, "bond");
  std::vector<gbm::BondParams> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = {kn[k], ks[k], ten[k], coh[k], tan_fa[k], mcf[k]};
  s.add_parallel_bonds(a, b, p, rmul);
}

void add_smooth_joints(Simulation& s, const std::vector<Tag>& a, const std::vector<Tag>& b,
                       const Column& kn, const Column& ks, const Column& fric, const Column& tan_da,
                       const Column& ten, const Column& coh, const Column& tan_fa,
                       const Column& rmul, const DArray& normals,
                       const std::vector<std::uint8_t>& bonded) {
  const std::size_t n = a.size();
  require_lengths(n, {&kn, &ks, &fric, &tan_da, &ten, &coh, &tan_fa, &rmul}, "joint");
  if (normals.ndim() != 2 || normals.shape(1) != 2 ||
      static_cast<std::size_t>(normals.shape(0)) != n)
    gbm::fail_input("normals must have shape (", n, ", 2)");
  std::vector<gbm::JointParams> p(n);
  std::vector<gbm::Vec2> nrm(n);
  const auto nv = normals.unchecked<2>();
  for (std::size_t k = 0; k < n; ++k) {
    p[k] = {kn[k], ks[k], fric[k], tan_da[k], ten[k], coh[k], tan_fa[k]};
    nrm[k] = gbm::Vec2(nv(k, 0), nv(k, 1));
  }
  s.add_smooth_joints(a, b, p, rmul, nrm, bonded);
}

/// One numpy column per parameter of `visit` (visit_bond_params or visit_joint_params), named as
/// PFC names it, for every row of `rows`.
template <class Params, class Visit>
void add_param_columns(py::dict& d, const std::vector<Params>& rows, Visit visit) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  std::vector<py::array_t<Real>> columns;
  const Params probe;
  visit(
      [&](const char* name, const Real&) {
        columns.emplace_back(n);
        d[name] = columns.back();
      },
      probe);
  for (py::ssize_t k = 0; k < n; ++k) {
    std::size_t c = 0;
    visit([&](const char*, const Real& v) { columns[c++].mutable_data()[k] = v; }, rows[k]);
  }
}

void add_flat_joints(Simulation& s, const std::vector<Tag>& a, const std::vector<Tag>& b,
                     const Column& kn, const Column& ks, const Column& ten, const Column& coh,
                     const Column& tan_fa, const Column& fric,
                     const std::vector<std::int32_t>& n_elements, const Column& rmul,
                     const Column& gap0, const std::vector<std::uint8_t>& bonded) {
  const std::size_t n = a.size();
  require_lengths(n, {&kn, &ks, &ten, &coh, &tan_fa, &fric, &rmul, &gap0}, "flat joint");
  std::vector<gbm::FlatJointParams> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = {kn[k], ks[k], ten[k], coh[k], tan_fa[k], fric[k]};
  s.add_flat_joints(a, b, p, n_elements, rmul, gap0, bonded);
}

/// The flat-joint table: per joint, and per element as (F, kMaxFlatElements) arrays (slots past
/// a joint's n_elements hold zeros and state 0).
py::dict flat_joints(const Simulation& s) {
  const gbm::FlatJointTable& F = s.flat_joints();
  const auto nf = static_cast<py::ssize_t>(F.size());
  constexpr py::ssize_t ne = gbm::kMaxFlatElements;
  py::dict d;
  d["tag_a"] = copy_of(F.tag_a);
  d["tag_b"] = copy_of(F.tag_b);
  d["fn"] = copy_of(F.fn);
  d["fs"] = copy_of(F.fs);
  d["moment"] = copy_of(F.moment);
  d["n_elements"] = member_of(F.geometry, [](const gbm::FlatJointGeometry& g) { return g.n; });
  d["radius"] = member_of(F.geometry, [](const gbm::FlatJointGeometry& g) { return g.radius; });
  d["gap0"] = member_of(F.geometry, [](const gbm::FlatJointGeometry& g) { return g.gap0; });
  d["gap"] = member_of(F.vars, [](const gbm::FlatJointVars& v) { return v.gap; });
  d["rotation"] = member_of(F.vars, [](const gbm::FlatJointVars& v) { return v.rotation; });
  py::array_t<Real> efn({nf, ne}), efs({nf, ne});
  py::array_t<std::uint8_t> est({nf, ne});
  auto wn = efn.mutable_unchecked<2>();
  auto ws = efs.mutable_unchecked<2>();
  auto wt = est.mutable_unchecked<2>();
  for (py::ssize_t q = 0; q < nf; ++q)
    for (py::ssize_t e = 0; e < ne; ++e) {
      wn(q, e) = F.vars[q].fn[e];
      ws(q, e) = F.vars[q].fs[e];
      wt(q, e) = F.vars[q].state[e];
    }
  d["element_fn"] = efn;
  d["element_fs"] = efs;
  d["element_state"] = est;
  add_param_columns(d, F.params, [](auto&& f, const gbm::FlatJointParams& p) {
    gbm::visit_flat_joint_params(f, p);
  });
  return d;
}

py::dict bonds(const Simulation& s) {
  const gbm::BondTable& B = s.bonds();
  py::dict d;
  d["tag_a"] = copy_of(B.tag_a);
  d["tag_b"] = copy_of(B.tag_b);
  d["fn"] = copy_of(B.fn);
  d["fs"] = copy_of(B.fs);
  d["moment"] = copy_of(B.moment);
  d["state"] = copy_of(B.state);
  d["area"] = member_of(B.section, [](const gbm::BondSection& x) { return x.area; });
  d["radius"] = member_of(B.section, [](const gbm::BondSection& x) { return x.radius; });
  d["inertia"] = member_of(B.section, [](const gbm::BondSection& x) { return x.inertia; });
  add_param_columns(d, B.params,
                    [](auto&& f, const gbm::BondParams& p) { gbm::visit_bond_params(f, p); });
  return d;
}

py::dict joints(const Simulation& s) {
  const gbm::JointTable& J = s.joints();
  py::dict d;
  d["tag_a"] = copy_of(J.tag_a);
  d["tag_b"] = copy_of(J.tag_b);
  d["nx"] = copy_of(J.nx);
  d["ny"] = copy_of(J.ny);
  d["area"] = copy_of(J.area);
  d["un"] = member_of(J.vars, [](const gbm::JointVars& v) { return v.un; });
  d["dilation"] = member_of(J.vars, [](const gbm::JointVars& v) { return v.dilation; });
  d["fn"] = member_of(J.vars, [](const gbm::JointVars& v) { return v.fn; });
  d["fs"] = member_of(J.vars, [](const gbm::JointVars& v) { return v.fs; });
  d["state"] = member_of(J.vars, [](const gbm::JointVars& v) { return v.state; });
  d["slip"] = copy_of(J.slip);
  add_param_columns(d, J.params,
                    [](auto&& f, const gbm::JointParams& p) { gbm::visit_joint_params(f, p); });
  return d;
}

py::dict contacts(const Simulation& s) {
  const gbm::ContactTable& C = s.contacts();
  py::dict d;
  d["i"] = copy_of(C.i);
  d["j"] = copy_of(C.j);
  d["fn"] = copy_of(C.fn);
  d["fs"] = copy_of(C.fs);
  d["kn"] = copy_of(C.kn);
  d["ks"] = copy_of(C.ks);
  return d;
}

/// The crack log as one numpy column per field of gbm::visit_crack_fields.
py::dict cracks(const Simulation& s) {
  const std::vector<gbm::CrackEvent>& events = s.cracks();
  const auto n = static_cast<py::ssize_t>(events.size());
  std::vector<py::array> columns;
  py::dict d;
  const gbm::CrackEvent probe;
  gbm::visit_crack_fields(
      [&](const char* name, const auto& m) {
        py::array_t<std::decay_t<decltype(m)>> a(n);
        columns.push_back(a);
        d[name] = a;
      },
      probe);
  for (py::ssize_t k = 0; k < n; ++k) {
    std::size_t c = 0;
    gbm::visit_crack_fields(
        [&](const char*, const auto& m) {
          using T = std::decay_t<decltype(m)>;
          static_cast<T*>(columns[c++].mutable_data())[k] = m;
        },
        events[k]);
  }
  return d;
}

}  // namespace

void export_links(SimulationClass& c) {
  c.def("add_parallel_bonds", &add_parallel_bonds, py::arg("tags_a"), py::arg("tags_b"),
        py::arg("pb_kn"), py::arg("pb_ks"), py::arg("pb_ten"), py::arg("pb_coh"),
        py::arg("tan_pb_fa"), py::arg("pb_rmul"), py::arg("pb_mcf"));
  c.def("add_smooth_joints", &add_smooth_joints, py::arg("tags_a"), py::arg("tags_b"),
        py::arg("sj_kn"), py::arg("sj_ks"), py::arg("sj_fric"), py::arg("tan_sj_da"),
        py::arg("sj_ten"), py::arg("sj_coh"), py::arg("tan_sj_fa"), py::arg("sj_rmul"),
        py::arg("normals"), py::arg("bonded"));
  c.def("add_flat_joints", &add_flat_joints, py::arg("tags_a"), py::arg("tags_b"), py::arg("fj_kn"),
        py::arg("fj_ks"), py::arg("fj_ten"), py::arg("fj_coh"), py::arg("tan_fj_fa"),
        py::arg("fj_fric"), py::arg("fj_nr"), py::arg("fj_rmul"), py::arg("fj_gap0"),
        py::arg("bonded"));
  c.def("flat_joints", &flat_joints);
  c.def("pairs_within_gap", [](const Simulation& s, double gap) {
    std::vector<Tag> a, b;
    s.pairs_within_gap(gap, a, b);
    return py::make_tuple(copy_of(a), copy_of(b));
  });
  c.def("bonds", &bonds);
  c.def("joints", &joints);
  c.def("contacts", &contacts);
  c.def("cracks", &cracks);
}

}  // namespace gbm_py
