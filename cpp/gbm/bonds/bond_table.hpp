// Family 2: persistent SoA table of parallel bonds, installed at genesis, flagged on failure and
// compacted at the next neighbour-list rebuild.
#pragma once

#include <vector>

#include "gbm/core/types.hpp"
#include "gbm/models/parallel_bond.hpp"

namespace gbm {

struct BondTable {
  std::vector<Tag> ta, tb;            ///< (B) particle tags (stable)
  std::vector<Index> i, j;            ///< (B) current particle rows (refreshed at rebuild)
  std::vector<BondParams> params;     ///< (B) per-bond parameters (minerals differ)
  std::vector<BondSection> section;   ///< (B) R̄, Ā, Ī
  std::vector<Real> fn, fs, m;        ///< (B) N, N, N·m in the bond frame (n̂ from i to j)
  std::vector<std::uint8_t> state;    ///< (B) BondState; failed bonds wait for compaction
  std::vector<std::uint8_t> fresh;    ///< (B) 1 if it failed in the current step (to log)
  std::vector<Real> released;         ///< (B) J, strain energy at failure (for the crack log)
  std::vector<Real> fx, fy, mi, mj;   ///< (B) force on j (N), moments on i and j (N·m)
  std::vector<Index> adj_start, adj;  ///< CSR: (N + 1) offsets, (2B) entries 2b + side
  Index size() const { return static_cast<Index>(ta.size()); }

  /// Keep the rows where keep[b] != 0 (order preserved).
  void compact(const std::vector<std::uint8_t>& keep) {
    std::size_t w = 0;
    for (std::size_t b = 0; b < ta.size(); ++b) {
      if (!keep[b]) continue;
      ta[w] = ta[b];
      tb[w] = tb[b];
      i[w] = i[b];
      j[w] = j[b];
      params[w] = params[b];
      section[w] = section[b];
      fn[w] = fn[b];
      fs[w] = fs[b];
      m[w] = m[b];
      state[w] = state[b];
      ++w;
    }
    for (auto* v : {&ta, &tb}) v->resize(w);
    for (auto* v : {&i, &j}) v->resize(w);
    params.resize(w);
    section.resize(w);
    for (auto* v : {&fn, &fs, &m}) v->resize(w);
    state.resize(w);
    fresh.assign(w, 0);
    for (auto* v : {&fx, &fy, &mi, &mj, &released}) v->assign(w, 0.0);
  }
};

}  // namespace gbm
