// Family 3: persistent SoA table of smooth joints (grain boundaries). Small-strain semantics, as
// PFC's default: a joint stays in the table for the life of its two particles, bonded or not.
#pragma once

#include <vector>

#include "gbm/core/columns.hpp"
#include "gbm/core/types.hpp"
#include "gbm/models/smooth_joint.hpp"

namespace gbm {

struct JointTable {
  std::vector<Tag> tag_a, tag_b;    ///< (J) particle tags; tag_a on surface 1, tag_b on surface 2
  std::vector<Index> i, j;          ///< (J) current rows of tag_a and tag_b (refreshed at rebuild)
  std::vector<std::uint64_t> key;   ///< (J) pair_key(tag_a, tag_b), sorted copy in `sorted_keys`
  std::vector<JointParams> params;  ///< (J) per-joint parameters
  std::vector<Real> area;           ///< (J) m², A = 2λ min(R1, R2) t
  std::vector<Real> nx, ny;  ///< (J) unit joint normal n̂_j, fixed, n̂_j·(x_tb − x_ta) ≥ 0
  std::vector<JointVars> vars;        ///< (J) closure, dilation, forces, state
  std::vector<std::uint8_t> slip;     ///< (J) 1 if slipping in the last step
  std::vector<std::uint8_t> fresh;    ///< (J) 1 if its bond failed in the current step (to log)
  std::vector<Real> released;         ///< (J) J, strain energy lost at the bond's failure
  std::vector<Real> fx, fy, mi, mj;   ///< (J) force on j (N), moments on i and j (N·m)
  std::vector<Index> adj_start, adj;  ///< CSR: (N + 1) offsets, (2J) entries 2q + side
  std::vector<std::uint64_t> sorted_keys;  ///< (J) ascending, to keep joint pairs off the contacts
  Index size() const { return static_cast<Index>(tag_a.size()); }

  /// Keep the rows where keep[q] != 0 (order preserved); the forces start at zero.
  void compact(const std::vector<std::uint8_t>& keep);
};

/// f(name, role, t.column...) for each stored column, in the order of the checkpoint (the
/// adjacency and sorted_keys are derived).
template <class F, class... T>
void visit_joint_columns(F&& f, T&... t) {
  f("tag_a", kKept, t.tag_a...);
  f("tag_b", kKept, t.tag_b...);
  f("i", kKept, t.i...);
  f("j", kKept, t.j...);
  f("key", kKept, t.key...);
  f("params", kKept, t.params...);
  f("area", kKept, t.area...);
  f("nx", kKept, t.nx...);
  f("ny", kKept, t.ny...);
  f("vars", kKept, t.vars...);
  f("slip", kKept, t.slip...);
  f("fresh", kKept, t.fresh...);
  f("released", kKept, t.released...);
  f("fx", kPerStep, t.fx...);
  f("fy", kPerStep, t.fy...);
  f("mi", kPerStep, t.mi...);
  f("mj", kPerStep, t.mj...);
}

inline void JointTable::compact(const std::vector<std::uint8_t>& keep) {
  compact_columns([](auto&& f, JointTable& t) { visit_joint_columns(f, t); }, *this, keep);
}

}  // namespace gbm
