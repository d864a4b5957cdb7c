// The contact tables of family 1 (linear contacts between discs) and of disc–wall contacts,
// rebuilt at every neighbour-list rebuild; the shear force history survives by tag-pair key.
#pragma once

#include <cstdint>
#include <vector>

#include "gbm/core/types.hpp"

namespace gbm {

/// Family 1: linear frictional contacts between discs, one row per Verlet candidate pair.
/// Frame per contact: n̂ from particle i to particle j, t̂ = ẑ × n̂.
struct ContactTable {
  std::vector<Index> i, j;         ///< (C) particle rows, i < j
  std::vector<std::uint64_t> key;  ///< (C) pair_key(tag_i, tag_j): history survives rebuilds
  std::vector<Real> kn, ks, mu;    ///< (C) N/m, N/m, –
  std::vector<Real> fn;            ///< (C) N, normal force at t, compression positive
  std::vector<Real> fs;            ///< (C) N, shear force at t along t̂ (the history)
  std::vector<Real> fx, fy;        ///< (C) N, force on particle j (particle i gets the opposite)
  std::vector<Real> mi, mj;        ///< (C) N·m, moment on particles i and j
  std::vector<Index> adj_start;    ///< (N + 1) CSR offsets into adj
  std::vector<Index> adj;          ///< (2C) entries 2c + side (side 0: i, 1: j), ascending c
  Index size() const { return static_cast<Index>(i.size()); }
};

/// f(name, t.column...) for each stored column (the adjacency is derived from i and j).
template <class F, class... T>
void visit_contact_columns(F&& f, T&... t) {
  f("i", t.i...);
  f("j", t.j...);
  f("key", t.key...);
  f("kn", t.kn...);
  f("ks", t.ks...);
  f("mu", t.mu...);
  f("fn", t.fn...);
  f("fs", t.fs...);
  f("fx", t.fx...);
  f("fy", t.fy...);
  f("mi", t.mi...);
  f("mj", t.mj...);
}

/// Disc–wall linear contacts, one row per candidate (particle, wall).
struct WallContactTable {
  std::vector<Index> particle;     ///< (W) particle row
  std::vector<int> wall;           ///< (W) wall index
  std::vector<std::uint64_t> key;  ///< (W) (tag << 16) | wall
  std::vector<Real> kn, ks, mu;    ///< (W) N/m, N/m, –
  std::vector<Real> fn, fs;        ///< (W) N; frame n̂ from particle to wall, t̂ = ẑ × n̂
  std::vector<Real> fx, fy;        ///< (W) N, force on the particle
  std::vector<Real> moment;        ///< (W) N·m, moment on the particle
  Index size() const { return static_cast<Index>(particle.size()); }
};

template <class F, class... T>
void visit_wall_contact_columns(F&& f, T&... t) {
  f("particle", t.particle...);
  f("wall", t.wall...);
  f("key", t.key...);
  f("kn", t.kn...);
  f("ks", t.ks...);
  f("mu", t.mu...);
  f("fn", t.fn...);
  f("fs", t.fs...);
  f("fx", t.fx...);
  f("fy", t.fy...);
  f("moment", t.moment...);
}

}  // namespace gbm
