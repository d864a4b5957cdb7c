#include "gbm/lists/rebuild.hpp"

#include <algorithm>
#include <cmath>

#include "gbm/forces/pair_frame.hpp"

namespace gbm {

namespace {

/// (key, shear force) of every loaded contact and wall contact, sorted by key (wall keys are
/// complemented: a key space disjoint from the tag pairs').
void remember_shear_history(const State& state, Workspace& work) {
  const ContactTable& C = state.contacts;
  const WallContactTable& W = state.wall_contacts;
  work.history.clear();
  for (Index c = 0; c < C.size(); ++c)
    if (C.fs[c] != 0.0) work.history.emplace_back(C.key[c], C.fs[c]);
  for (Index c = 0; c < W.size(); ++c)
    if (W.fs[c] != 0.0) work.history.emplace_back(~W.key[c], W.fs[c]);
  std::sort(work.history.begin(), work.history.end());
}

Real recall(const Workspace& work, std::uint64_t key) {
  const auto& h = work.history;
  auto it = std::lower_bound(h.begin(), h.end(), std::make_pair(key, -HUGE_VAL));
  return (it != h.end() && it->first == key) ? it->second : 0.0;
}

/// Drop the candidate pairs of the contact list that are smooth- or flat-joint pairs.
void exclude_joint_pairs(const State& state, ContactTable& C) {
  const std::vector<std::uint64_t>& keys = state.joints.sorted_keys;
  const std::vector<std::uint64_t>& flat = state.flat_joints.sorted_keys;
  if (keys.empty() && flat.empty()) return;  // a scene without joints pays nothing
  const TagArray& tag = state.particles.tag;
  std::size_t w = 0;
  for (std::size_t c = 0; c < C.i.size(); ++c) {
    const std::uint64_t key = pair_key(tag[C.i[c]], tag[C.j[c]]);
    if (std::binary_search(keys.begin(), keys.end(), key) ||
        std::binary_search(flat.begin(), flat.end(), key))
      continue;
    C.i[w] = C.i[c];
    C.j[w] = C.j[c];
    ++w;
  }
  C.i.resize(w);
  C.j.resize(w);
}

void build_contacts(const Model& model, State& state, Workspace& work, Real skin) {
  const ParticleState& P = state.particles;
  ContactTable& C = state.contacts;
  build_pairs(P.pos, P.radius, skin, work.grid, C.i, C.j);
  exclude_joint_pairs(state, C);  // a smooth-joint pair never also gets a linear contact
  const Index nc = static_cast<Index>(C.i.size());
  C.key.resize(nc);
  C.kn.resize(nc);
  C.ks.resize(nc);
  C.mu.assign(nc, model.linear.fric);
  C.fn.assign(nc, 0.0);
  C.fs.resize(nc);
  for (auto* column : {&C.fx, &C.fy, &C.mi, &C.mj}) column->assign(nc, 0.0);
  for (Index c = 0; c < nc; ++c) {
    const Index a = C.i[c], b = C.j[c];
    C.key[c] = pair_key(P.tag[a], P.tag[b]);
    linear_pair_stiffness(model.linear, model.thickness, P.radius[a], P.radius[b], C.kn[c],
                          C.ks[c]);
    C.fs[c] = recall(work, C.key[c]);
  }
  build_adjacency(P.size(), C.i, C.j, C.adj_start, C.adj, work.grid.cursor);
}

void build_wall_contacts(const Model& model, State& state, const Workspace& work, Real skin) {
  const ParticleState& P = state.particles;
  WallContactTable& W = state.wall_contacts;
  W.particle.clear();
  W.wall.clear();
  for (int w = 0; w < static_cast<int>(state.walls.size()); ++w) {
    const Wall& wl = state.walls[w];
    for (Index k = 0; k < P.size(); ++k) {
      const Real d = (P.pos.row(k).transpose() - wl.point).dot(wl.normal);
      if (d < P.radius[k] + skin) {
        W.particle.push_back(k);
        W.wall.push_back(w);
      }
    }
  }
  const Index nw = W.size();
  for (auto* column : {&W.kn, &W.ks, &W.mu, &W.fs}) column->resize(nw);
  W.key.resize(nw);
  for (auto* column : {&W.fn, &W.fx, &W.fy, &W.moment}) column->assign(nw, 0.0);
  for (Index c = 0; c < nw; ++c) {
    W.key[c] = (static_cast<std::uint64_t>(P.tag[W.particle[c]]) << 16) |
               static_cast<std::uint64_t>(W.wall[c]);
    linear_wall_stiffness(model.linear, model.thickness, W.kn[c], W.ks[c]);
    W.mu[c] = state.walls[W.wall[c]].fric;
    W.fs[c] = recall(work, ~W.key[c]);
  }
}

}  // namespace

void add_springs(const Model& model, const State& state, StiffnessBound& bound) {
  const ParticleState& P = state.particles;
  const ContactTable& C = state.contacts;
  const WallContactTable& W = state.wall_contacts;
  for (Index c = 0; c < C.size(); ++c) {
    const Index a = C.i[c], b = C.j[c];
    const CentreLine line = centre_line(P, a, b);
    bound.add_pair(a, b, line.n, C.kn[c], C.ks[c], 0.0, P.radius[a], P.radius[b]);
  }
  for (Index c = 0; c < W.size(); ++c)
    bound.add_wall(W.particle[c], state.walls[W.wall[c]].normal, W.kn[c], W.ks[c],
                   P.radius[W.particle[c]]);
  const BondTable& B = state.bonds;
  for (Index b = 0; b < B.size(); ++b) {
    const Index a = B.i[b], c = B.j[b];
    const CentreLine line = centre_line(P, a, c);
    const BondParams& p = B.params[b];
    const BondSection& sec = B.section[b];
    bound.add_pair(a, c, line.n, p.kn * sec.area, p.ks * sec.area, p.kn * sec.inertia, P.radius[a],
                   P.radius[c]);
  }
  const JointTable& J = state.joints;
  for (Index q = 0; q < J.size(); ++q) {
    // the joint springs act along n̂_j and ŝ at the contact point, with lever arms r × e
    const Index a = J.i[q], c = J.j[q];
    const CentreLine line = centre_line(P, a, c);
    const Vec2 ri = line.n * (P.radius[a] + 0.5 * (line.len - P.radius[a] - P.radius[c]));
    const Vec2 rj = ri - line.d;
    const Vec2 nj(J.nx[q], J.ny[q]), sj(-J.ny[q], J.nx[q]);
    const Real area = J.area[q];
    bound.add_spring(a, c, nj, J.params[q].kn * area, cross(ri, nj), cross(rj, nj));
    bound.add_spring(a, c, sj, J.params[q].ks * area, cross(ri, sj), cross(rj, sj));
  }
  const FlatJointTable& F = state.flat_joints;
  for (Index q = 0; q < F.size(); ++q) {
    // every element bonded: K_n = k_n·2R̄t, K_s = k_s·2R̄t, K_θ = k_n·t(2R̄)³/12 (open or
    // unbonded elements only lower the stiffness, so this bounds every state)
    const Index a = F.i[q], c = F.j[q];
    const CentreLine line = centre_line(P, a, c);
    const FlatJointParams& p = F.params[q];
    const Real len = 2.0 * F.geometry[q].radius, area = len * model.thickness;
    bound.add_pair(a, c, line.n, p.kn * area, p.ks * area, p.kn * area * len * len / 12.0,
                   P.radius[a], P.radius[c]);
  }
}

namespace {

/// The stability limit over every spring that can act before the next rebuild (Gershgorin).
Real stability_bound(const Model& model, const State& state, Workspace& work) {
  work.bound.reset(state.particles);
  add_springs(model, state, work.bound);
  return work.bound.limit();
}

}  // namespace

Real rebuild_lists(const Model& model, State& state, Workspace& work, Real skin) {
  remember_shear_history(state, work);
  refresh_joint_rows(state, work);
  refresh_flat_joint_rows(state, work);
  build_contacts(model, state, work, skin);
  refresh_bond_rows(state, work);
  build_wall_contacts(model, state, work, skin);
  state.pos_at_build = state.particles.pos;
  state.clock.max_disp = 0.0;
  for (Wall& w : state.walls) w.moved.setZero();
  return stability_bound(model, state, work);
}

}  // namespace gbm
