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

namespace {
/// A table whose links live as long as both particles (smooth and flat joints): drop the links
/// of removed particles, refresh the others' rows from their tags, rebuild the adjacency.
template <class Table>
void refresh_persistent_rows(const ParticleState& P, Table& T, Workspace& work) {
  bool all_alive = true;
  work.keep.assign(static_cast<std::size_t>(T.size()), 1);
  for (Index q = 0; q < T.size(); ++q) {
    if (P.contains(T.tag_a[q]) && P.contains(T.tag_b[q])) {
      T.i[q] = P.rtag[T.tag_a[q]];
      T.j[q] = P.rtag[T.tag_b[q]];
    } else {
      work.keep[q] = 0;
      all_alive = false;
    }
  }
  if (!all_alive) {
    T.compact(work.keep);
    T.sorted_keys = T.key;
    std::sort(T.sorted_keys.begin(), T.sorted_keys.end());
  }
  build_adjacency(P.size(), T.i, T.j, T.adj_start, T.adj, work.grid.cursor);
}
}  // namespace

void refresh_joint_rows(State& state, Workspace& work) {
  refresh_persistent_rows(state.particles, state.joints, work);
}

void refresh_flat_joint_rows(State& state, Workspace& work) {
  refresh_persistent_rows(state.particles, state.flat_joints, work);
}

}  // namespace gbm
