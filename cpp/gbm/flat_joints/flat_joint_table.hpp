// Family 4: persistent SoA table of flat joints (PFC `flatjoint`). A flat joint stays in the
// table for the life of its two particles, broken or not: its gap comes from the centre
// distance, so a fully broken joint is a frictional, compression-only contact of its own
// interface, and the pair never also gets a linear contact.
#pragma once

#include <vector>

#include "gbm/core/columns.hpp"
#include "gbm/core/types.hpp"
#include "gbm/models/flat_joint.hpp"

namespace gbm {

struct FlatJointTable {
  std::vector<Tag> tag_a, tag_b;            ///< (F) particle tags; n̂ points from a to b
  std::vector<Index> i, j;                  ///< (F) current rows of tag_a and tag_b
  std::vector<std::uint64_t> key;           ///< (F) pair_key(tag_a, tag_b)
  std::vector<FlatJointParams> params;      ///< (F) per-joint parameters
  std::vector<FlatJointGeometry> geometry;  ///< (F) N, R̄, g0, d0
  std::vector<FlatJointVars> vars;          ///< (F) gap, rotation, element forces and states
  std::vector<Real> fn, fs, moment;         ///< (F) N, N, N·m resultants on b (compression +)
  std::vector<std::uint8_t> fresh;          ///< (F) bit e: element e broke this step (to log)
  std::vector<Real> released;               ///< (F) J, strain energy lost this step
  std::vector<Real> fx, fy, mi, mj;         ///< (F) force on j (N), moments on i and j (N·m)
  std::vector<Index> adj_start, adj;        ///< CSR: (N + 1) offsets, (2F) entries 2f + side
  std::vector<std::uint64_t> sorted_keys;   ///< (F) ascending, to keep these pairs off contacts
  Index size() const { return static_cast<Index>(tag_a.size()); }

  /// Keep the rows where keep[f] != 0 (order preserved); the per-step columns start at zero.
  void compact(const std::vector<std::uint8_t>& keep);
};

/// f(name, role, t.column...) for each stored column, in the order of the checkpoint.
template <class F, class... T>
void visit_flat_joint_columns(F&& f, T&... t) {
  f("tag_a", kKept, t.tag_a...);
  f("tag_b", kKept, t.tag_b...);
  f("i", kKept, t.i...);
  f("j", kKept, t.j...);
  f("key", kKept, t.key...);
  f("params", kKept, t.params...);
  f("geometry", kKept, t.geometry...);
  f("vars", kKept, t.vars...);
  f("fn", kKept, t.fn...);
  f("fs", kKept, t.fs...);
  f("moment", kKept, t.moment...);
  f("fresh", kKept, t.fresh...);
  f("released", kKept, t.released...);
  f("fx", kPerStep, t.fx...);
  f("fy", kPerStep, t.fy...);
  f("mi", kPerStep, t.mi...);
  f("mj", kPerStep, t.mj...);
}

inline void FlatJointTable::compact(const std::vector<std::uint8_t>& keep) {
  compact_columns([](auto&& f, FlatJointTable& t) { visit_flat_joint_columns(f, t); }, *this, keep);
}

}  // namespace gbm
