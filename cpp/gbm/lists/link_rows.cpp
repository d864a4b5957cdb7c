// The link tables follow their particles' tags to the current rows at every rebuild.
#include <algorithm>

#include "gbm/lists/rebuild.hpp"

namespace gbm {

void build_adjacency(Index n, const std::vector<Index>& first, const std::vector<Index>& second,
                     std::vector<Index>& start, std::vector<Index>& adj,
                     std::vector<Index>& cursor) {
  const Index np = static_cast<Index>(first.size());
  start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Index p = 0; p < np; ++p) {
    ++start[first[p] + 1];
    ++start[second[p] + 1];
  }
  for (Index k = 0; k < n; ++k) start[k + 1] += start[k];
  adj.resize(2 * static_cast<std::size_t>(np));
  cursor.assign(start.begin(), start.end() - 1);
  for (Index p = 0; p < np; ++p) {
    adj[cursor[first[p]]++] = 2 * p;
    adj[cursor[second[p]]++] = 2 * p + 1;
  }
}

void refresh_bond_rows(State& state, Workspace& work) {
  const ParticleState& P = state.particles;
  BondTable& B = state.bonds;
  work.keep.assign(static_cast<std::size_t>(B.size()), 0);
  for (Index b = 0; b < B.size(); ++b) {
    const Tag ta = B.tag_a[b], tb = B.tag_b[b];
    const bool alive = P.contains(ta) && P.contains(tb);
    work.keep[b] = (B.state[b] == kBonded && alive) ? 1 : 0;
    if (alive) {
      B.i[b] = P.rtag[ta];
      B.j[b] = P.rtag[tb];
    }
  }
  B.compact(work.keep);
  build_adjacency(P.size(), B.i, B.j, B.adj_start, B.adj, work.grid.cursor);
}

void refresh_joint_rows(State& state, Workspace& work) {
  // joints live as long as both particles
  const ParticleState& P = state.particles;
  JointTable& J = state.joints;
  bool all_alive = true;
  work.keep.assign(static_cast<std::size_t>(J.size()), 1);
  for (Index q = 0; q < J.size(); ++q) {
    if (P.contains(J.tag_a[q]) && P.contains(J.tag_b[q])) {
      J.i[q] = P.rtag[J.tag_a[q]];
      J.j[q] = P.rtag[J.tag_b[q]];
    } else {
      work.keep[q] = 0;
      all_alive = false;
    }
  }
  if (!all_alive) {
    J.compact(work.keep);
    J.sorted_keys = J.key;
    std::sort(J.sorted_keys.begin(), J.sorted_keys.end());
  }
  build_adjacency(P.size(), J.i, J.j, J.adj_start, J.adj, work.grid.cursor);
}

void refresh_flat_joint_rows(State& state, Workspace& work) {
  // flat joints live as long as both particles
  const ParticleState& P = state.particles;
  FlatJointTable& F = state.flat_joints;
  bool all_alive = true;
  work.keep.assign(static_cast<std::size_t>(F.size()), 1);
  for (Index q = 0; q < F.size(); ++q) {
    if (P.contains(F.tag_a[q]) && P.contains(F.tag_b[q])) {
      F.i[q] = P.rtag[F.tag_a[q]];
      F.j[q] = P.rtag[F.tag_b[q]];
    } else {
      work.keep[q] = 0;
      all_alive = false;
    }
  }
  if (!all_alive) {
    F.compact(work.keep);
    F.sorted_keys = F.key;
    std::sort(F.sorted_keys.begin(), F.sorted_keys.end());
  }
  build_adjacency(P.size(), F.i, F.j, F.adj_start, F.adj, work.grid.cursor);
}

}  // namespace gbm
