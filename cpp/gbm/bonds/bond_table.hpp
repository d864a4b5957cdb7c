// Family 2: persistent SoA table of parallel bonds, installed at genesis, flagged on failure and
// compacted at the next neighbour-list rebuild.
#pragma once

#include <vector>

#include "gbm/core/columns.hpp"
#include "gbm/core/types.hpp"
#include "gbm/models/parallel_bond.hpp"

namespace gbm {

struct BondTable {
  std::vector<Tag> tag_a, tag_b;      ///< (B) particle tags (stable)
  std::vector<Index> i, j;            ///< (B) current particle rows (refreshed at rebuild)
  std::vector<BondParams> params;     ///< (B) per-bond parameters (minerals differ)
  std::vector<BondSection> section;   ///< (B) R̄, Ā, Ī
  std::vector<Real> fn, fs, moment;   ///< (B) N, N, N·m in the bond frame (n̂ from i to j)
  std::vector<std::uint8_t> state;    ///< (B) BondState; failed bonds wait for compaction
  std::vector<std::uint8_t> fresh;    ///< (B) 1 if it failed in the current step (to log)
  std::vector<Real> released;         ///< (B) J, strain energy at failure (for the crack log)
  std::vector<Real> fx, fy, mi, mj;   ///< (B) force on j (N), moments on i and j (N·m)
  std::vector<Index> adj_start, adj;  ///< CSR: (N + 1) offsets, (2B) entries 2b + side
  Index size() const { return static_cast<Index>(tag_a.size()); }

  /// Keep the rows where keep[b] != 0 (order preserved); the per-step columns start at zero.
  void compact(const std::vector<std::uint8_t>& keep);
};

/// f(name, role, t.column...) for each stored column, in the order of the checkpoint. A kept
/// column survives compaction row by row; a per-step one is zeroed by it.
template <class F, class... T>
void visit_bond_columns(F&& f, T&... t) {
  f("tag_a", kKept, t.tag_a...);
  f("tag_b", kKept, t.tag_b...);
  f("i", kKept, t.i...);
  f("j", kKept, t.j...);
  f("params", kKept, t.params...);
  f("section", kKept, t.section...);
  f("fn", kKept, t.fn...);
  f("fs", kKept, t.fs...);
  f("moment", kKept, t.moment...);
  f("state", kKept, t.state...);
  f("fresh", kPerStep, t.fresh...);
  f("released", kPerStep, t.released...);
  f("fx", kPerStep, t.fx...);
  f("fy", kPerStep, t.fy...);
  f("mi", kPerStep, t.mi...);
  f("mj", kPerStep, t.mj...);
}

inline void BondTable::compact(const std::vector<std::uint8_t>& keep) {
  compact_columns([](auto&& f, BondTable& t) { visit_bond_columns(f, t); }, *this, keep);
}

}  // namespace gbm
