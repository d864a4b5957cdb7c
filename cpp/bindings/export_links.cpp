// Links and contacts: installing parallel bonds and smooth joints, their tables, the contact
// table and the crack log, as numpy columns.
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
