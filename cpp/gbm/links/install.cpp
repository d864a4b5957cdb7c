#include "gbm/links/install.hpp"

#include <algorithm>
#include <cmath>

#include "gbm/contacts/neighbor_list.hpp"
#include "gbm/core/errors.hpp"

namespace gbm {

namespace {

/// Link k (a bond or a joint, `what`) between tags a and b: both exist and differ.
void require_link(const ParticleState& p, Tag a, Tag b, std::size_t k, const char* what) {
  p.index_of(a);  // throws for a missing tag
  p.index_of(b);
  if (a == b) fail_input(what, " ", k, " joins particle tag ", a, " to itself");
}

/// Per-link parameter `name`[k]: finite and >= 0.
void require_non_negative_at(const char* name, std::size_t k, Real v) {
  if (!(v >= 0.0) || !std::isfinite(v))
    fail_input(name, "[", k, "] = ", v, " is not allowed: it must be finite and >= 0");
}

/// Per-link parameter `name`[k]: finite and > 0.
void require_positive_at(const char* name, std::size_t k, Real v) {
  if (!(v > 0.0) || !std::isfinite(v))
    fail_input(name, "[", k, "] = ", v, " is not allowed: it must be finite and > 0");
}

/// No pair a[k], b[k] has a flat joint already (it would get `what` besides).
void require_no_flat_joint(const State& state, const std::vector<Tag>& a, const std::vector<Tag>& b,
                           const char* what) {
  const std::vector<std::uint64_t>& flat = state.flat_joints.sorted_keys;
  if (flat.empty()) return;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::binary_search(flat.begin(), flat.end(), pair_key(a[k], b[k])))
      fail_input("particle tags ", a[k], " and ", b[k], " have a flat joint and would get ", what,
                 " too: one link per pair is allowed");
}

/// Every argument of install_smooth_joints, and no pair twice or also bonded.
void check_joints(const State& state, const std::vector<Tag>& a, const std::vector<Tag>& b,
                  const std::vector<JointParams>& params, const std::vector<Real>& rmul,
                  const std::vector<Vec2>& normal, const std::vector<std::uint8_t>& bonded) {
  const ParticleState& particles = state.particles;
  const BondTable& bonds = state.bonds;
  const JointTable& joints = state.joints;
  const std::size_t nj = a.size();
  if (b.size() != nj || params.size() != nj || rmul.size() != nj || normal.size() != nj ||
      bonded.size() != nj)
    fail_input("joint arrays must have the same length: tags_a ", a.size(), ", tags_b ", b.size(),
               ", parameters ", params.size(), ", sj_rmul ", rmul.size(), ", normals ",
               normal.size(), ", bonded ", bonded.size());
  std::vector<std::uint64_t> keys;
  keys.reserve(nj + static_cast<std::size_t>(joints.size()));
  for (std::size_t k = 0; k < nj; ++k) {
    require_link(particles, a[k], b[k], k, "joint");
    const JointParams& p = params[k];
    require_non_negative_at("sj_kn", k, p.kn);
    require_non_negative_at("sj_ks", k, p.ks);
    require_non_negative_at("sj_fric", k, p.fric);
    require_non_negative_at("tan(sj_da)", k, p.tan_da);
    require_non_negative_at("sj_ten", k, p.ten);
    require_non_negative_at("sj_coh", k, p.coh);
    require_non_negative_at("tan(sj_fa)", k, p.tan_fa);
    require_positive_at("sj_rmul", k, rmul[k]);
    Vec2 unit;
    if (!unit_direction(normal[k], unit))
      fail_input("joint normal[", k, "] = (", normal[k].x(), ", ", normal[k].y(),
                 ") is not allowed: it must be a finite, non-zero vector");
    const Vec2 centre_line =
        (particles.pos.row(particles.index_of(b[k])) - particles.pos.row(particles.index_of(a[k])))
            .transpose();
    if (std::abs(unit.dot(centre_line)) < 1e-6 * centre_line.norm())
      fail_input("joint normal[", k, "] = (", normal[k].x(), ", ", normal[k].y(),
                 ") is not allowed: it is perpendicular to the centre line of tags ", a[k], " and ",
                 b[k], ", so which side each particle is on is undefined");
    if (bonded[k] > 1)
      fail_input("bonded[", k, "] = ", int(bonded[k]), " is not allowed: it must be 0 or 1");
    keys.push_back(pair_key(a[k], b[k]));
  }
  keys.insert(keys.end(), joints.key.begin(), joints.key.end());
  std::sort(keys.begin(), keys.end());
  const auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end())
    fail_input("particle tags ", (*dup >> 32), " and ", (*dup & 0xffffffffu),
               " would get two smooth joints: one joint per pair is allowed");
  for (Index q = 0; q < bonds.size(); ++q) {
    if (bonds.state[q] != kBonded) continue;
    if (std::binary_search(keys.begin(), keys.end(), pair_key(bonds.tag_a[q], bonds.tag_b[q])))
      fail_input("particle tags ", bonds.tag_a[q], " and ", bonds.tag_b[q],
                 " have a parallel bond and would get a smooth joint too: a pair is either "
                 "inside a grain (bond) or across a grain boundary (joint)");
  }
  require_no_flat_joint(state, a, b, "a smooth joint");
}

}  // namespace

void install_parallel_bonds(const Model& model, State& state, const std::vector<Tag>& a,
                            const std::vector<Tag>& b, const std::vector<BondParams>& params,
                            const std::vector<Real>& rmul) {
  const ParticleState& particles = state.particles;
  BondTable& bonds = state.bonds;
  const JointTable& joints = state.joints;
  const std::size_t nb = a.size();
  if (b.size() != nb || params.size() != nb || rmul.size() != nb)
    fail_input("bond arrays must have the same length: tags_a ", a.size(), ", tags_b ", b.size(),
               ", parameters ", params.size(), ", pb_rmul ", rmul.size());
  std::vector<std::uint64_t> keys;
  keys.reserve(nb + bonds.tag_a.size());
  for (std::size_t k = 0; k < nb; ++k) {
    require_link(particles, a[k], b[k], k, "bond");
    const BondParams& p = params[k];
    require_non_negative_at("pb_kn", k, p.kn);
    require_non_negative_at("pb_ks", k, p.ks);
    require_non_negative_at("pb_ten", k, p.ten);
    require_non_negative_at("pb_coh", k, p.coh);
    require_non_negative_at("tan(pb_fa)", k, p.tan_fa);
    require_non_negative_at("pb_mcf", k, p.mcf);
    if (p.mcf > 1.0)
      fail_input("pb_mcf[", k, "] = ", p.mcf, " is not allowed: it must lie in [0, 1]");
    require_positive_at("pb_rmul", k, rmul[k]);
    keys.push_back(pair_key(a[k], b[k]));
  }
  for (Index k = 0; k < bonds.size(); ++k)
    if (bonds.state[k] == kBonded) keys.push_back(pair_key(bonds.tag_a[k], bonds.tag_b[k]));
  std::sort(keys.begin(), keys.end());
  const auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end())
    fail_input("particle tags ", (*dup >> 32), " and ", (*dup & 0xffffffffu),
               " would get two parallel bonds: one bond per pair is allowed");
  for (std::size_t k = 0; k < nb; ++k)
    if (std::binary_search(joints.sorted_keys.begin(), joints.sorted_keys.end(),
                           pair_key(a[k], b[k])))
      fail_input("particle tags ", a[k], " and ", b[k],
                 " have a smooth joint and would get a parallel bond too: a pair is either "
                 "inside a grain (bond) or across a grain boundary (joint)");
  require_no_flat_joint(state, a, b, "a parallel bond");
  for (std::size_t k = 0; k < nb; ++k) {
    const Index ia = particles.index_of(a[k]), ib = particles.index_of(b[k]);
    bonds.tag_a.push_back(a[k]);
    bonds.tag_b.push_back(b[k]);
    bonds.i.push_back(ia);
    bonds.j.push_back(ib);
    bonds.params.push_back(params[k]);
    bonds.section.push_back(
        BondSection::of(rmul[k], particles.radius[ia], particles.radius[ib], model.thickness));
    bonds.fn.push_back(0.0);
    bonds.fs.push_back(0.0);
    bonds.moment.push_back(0.0);
    bonds.state.push_back(kBonded);
  }
}

void pairs_within_gap(const State& state, Real gap, std::vector<Tag>& a, std::vector<Tag>& b) {
  const ParticleState& particles = state.particles;
  const BondTable& bonds = state.bonds;
  const JointTable& joints = state.joints;
  require_non_negative("gap", gap);
  std::vector<Index> first, second;
  CellGrid grid;
  build_pairs(particles.pos, particles.radius, gap, grid, first, second);
  // pairs already linked (an intact bond, a joint or a flat joint) are not candidates
  std::vector<std::uint64_t> linked = joints.sorted_keys;
  linked.insert(linked.end(), state.flat_joints.key.begin(), state.flat_joints.key.end());
  for (Index q = 0; q < bonds.size(); ++q)
    if (bonds.state[q] == kBonded) linked.push_back(pair_key(bonds.tag_a[q], bonds.tag_b[q]));
  std::sort(linked.begin(), linked.end());
  a.clear();
  b.clear();
  for (std::size_t k = 0; k < first.size(); ++k) {  // build_pairs: d < R_a + R_b + gap
    const Tag ta = particles.tag[first[k]], tb = particles.tag[second[k]];
    if (std::binary_search(linked.begin(), linked.end(), pair_key(ta, tb))) continue;
    a.push_back(std::min(ta, tb));
    b.push_back(std::max(ta, tb));
  }
}

void install_smooth_joints(const Model& model, State& state, const std::vector<Tag>& a,
                           const std::vector<Tag>& b, const std::vector<JointParams>& params,
                           const std::vector<Real>& rmul, const std::vector<Vec2>& normal,
                           const std::vector<std::uint8_t>& bonded) {
  check_joints(state, a, b, params, rmul, normal, bonded);
  const ParticleState& particles = state.particles;
  JointTable& J = state.joints;
  const std::size_t nj = a.size();
  for (std::size_t k = 0; k < nj; ++k) {
    const Index ia = particles.index_of(a[k]), ib = particles.index_of(b[k]);
    Vec2 n;
    unit_direction(normal[k], n);  // checked above
    // surface 2 is the side n̂_j points into: make it the side of the second particle
    if (n.dot((particles.pos.row(ib) - particles.pos.row(ia)).transpose()) < 0.0) n = -n;
    J.tag_a.push_back(a[k]);
    J.tag_b.push_back(b[k]);
    J.i.push_back(ia);
    J.j.push_back(ib);
    J.key.push_back(pair_key(a[k], b[k]));
    J.params.push_back(params[k]);
    J.area.push_back(2.0 * rmul[k] * std::min(particles.radius[ia], particles.radius[ib]) *
                     model.thickness);
    J.nx.push_back(n.x());
    J.ny.push_back(n.y());
    JointVars v;
    v.state = bonded[k] ? kJointBonded : kJointUnbonded;
    J.vars.push_back(v);
    J.slip.push_back(0);
    J.fresh.push_back(0);
    J.released.push_back(0.0);
    for (auto* col : {&J.fx, &J.fy, &J.mi, &J.mj}) col->push_back(0.0);
  }
  J.sorted_keys = J.key;
  std::sort(J.sorted_keys.begin(), J.sorted_keys.end());
}

void install_flat_joints(const Model& /*model*/, State& state, const std::vector<Tag>& a,
                         const std::vector<Tag>& b, const std::vector<FlatJointParams>& params,
                         const std::vector<std::int32_t>& n_elements, const std::vector<Real>& rmul,
                         const std::vector<Real>& gap0, const std::vector<std::uint8_t>& bonded) {
  const ParticleState& particles = state.particles;
  FlatJointTable& F = state.flat_joints;
  const std::size_t nf = a.size();
  if (b.size() != nf || params.size() != nf || n_elements.size() != nf || rmul.size() != nf ||
      gap0.size() != nf || bonded.size() != nf)
    fail_input("flat-joint arrays must have the same length: tags_a ", a.size(), ", tags_b ",
               b.size(), ", parameters ", params.size(), ", fj_nr ", n_elements.size(),
               ", fj_rmul ", rmul.size(), ", fj_gap0 ", gap0.size(), ", bonded ", bonded.size());
  std::vector<std::uint64_t> keys;
  keys.reserve(nf + F.key.size());
  for (std::size_t k = 0; k < nf; ++k) {
    require_link(particles, a[k], b[k], k, "flat joint");
    const FlatJointParams& p = params[k];
    require_non_negative_at("fj_kn", k, p.kn);
    require_non_negative_at("fj_ks", k, p.ks);
    require_non_negative_at("fj_ten", k, p.ten);
    require_non_negative_at("fj_coh", k, p.coh);
    require_non_negative_at("tan(fj_fa)", k, p.tan_fa);
    require_non_negative_at("fj_fric", k, p.fric);
    require_positive_at("fj_rmul", k, rmul[k]);
    require_non_negative_at("fj_gap0", k, gap0[k]);
    if (n_elements[k] < 1 || n_elements[k] > kMaxFlatElements)
      fail_input("fj_nr[", k, "] = ", n_elements[k], " is not allowed: a 2D flat joint has 1 to ",
                 kMaxFlatElements, " elements");
    if (bonded[k] > 1)
      fail_input("bonded[", k, "] = ", int(bonded[k]), " is not allowed: it must be 0 or 1");
    if (bonded[k] && gap0[k] > 0.0)
      fail_input("flat joint ", k, " is bonded with fj_gap0 = ", gap0[k],
                 " m: only elements with zero gap can be bonded (PFC); give fj_gap0 = 0 or "
                 "leave it unbonded");
    keys.push_back(pair_key(a[k], b[k]));
  }
  keys.insert(keys.end(), F.key.begin(), F.key.end());
  std::sort(keys.begin(), keys.end());
  const auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end())
    fail_input("particle tags ", (*dup >> 32), " and ", (*dup & 0xffffffffu),
               " would get two flat joints: one flat joint per pair is allowed");
  for (std::size_t k = 0; k < nf; ++k)
    if (std::binary_search(state.joints.sorted_keys.begin(), state.joints.sorted_keys.end(),
                           pair_key(a[k], b[k])))
      fail_input("particle tags ", a[k], " and ", b[k],
                 " have a smooth joint and would get a flat joint too: one link per pair");
  for (Index q = 0; q < state.bonds.size(); ++q) {
    if (state.bonds.state[q] != kBonded) continue;
    if (std::binary_search(keys.begin(), keys.end(),
                           pair_key(state.bonds.tag_a[q], state.bonds.tag_b[q])))
      fail_input("particle tags ", state.bonds.tag_a[q], " and ", state.bonds.tag_b[q],
                 " have a parallel bond and would get a flat joint too: one link per pair");
  }
  for (std::size_t k = 0; k < nf; ++k) {
    const Index ia = particles.index_of(a[k]), ib = particles.index_of(b[k]);
    F.tag_a.push_back(a[k]);
    F.tag_b.push_back(b[k]);
    F.i.push_back(ia);
    F.j.push_back(ib);
    F.key.push_back(pair_key(a[k], b[k]));
    F.params.push_back(params[k]);
    FlatJointGeometry geo;
    geo.n = n_elements[k];
    geo.radius = rmul[k] * std::min(particles.radius[ia], particles.radius[ib]);
    geo.gap0 = gap0[k];
    geo.d0 = (particles.pos.row(ib) - particles.pos.row(ia)).norm();
    F.geometry.push_back(geo);
    FlatJointVars v;
    v.gap = geo.gap0;
    for (int e = 0; e < geo.n; ++e) v.state[e] = bonded[k] ? kFlatBonded : kFlatUnbonded;
    F.vars.push_back(v);
    F.fresh.push_back(0);
    for (auto* col : {&F.fn, &F.fs, &F.moment, &F.released, &F.fx, &F.fy, &F.mi, &F.mj})
      col->push_back(0.0);
  }
  F.sorted_keys = F.key;
  std::sort(F.sorted_keys.begin(), F.sorted_keys.end());
}

}  // namespace gbm
