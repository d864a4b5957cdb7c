// Family 3: persistent SoA table of smooth joints (grain boundaries). Small-strain semantics, as
// PFC's default: a joint stays in the table for the life of its two particles, bonded or not.
#pragma once

#include <vector>

#include "gbm/core/types.hpp"
#include "gbm/models/smooth_joint.hpp"

namespace gbm {

struct JointTable {
  std::vector<Tag> ta, tb;          ///< (J) particle tags; ta is on surface 1, tb on surface 2
  std::vector<Index> i, j;          ///< (J) current rows of ta and tb (refreshed at rebuild)
  std::vector<std::uint64_t> key;   ///< (J) pair_key(ta, tb), sorted copy in `sorted_keys`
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
  Index size() const { return static_cast<Index>(ta.size()); }

  /// Keep the rows where keep[q] != 0 (order preserved).
  void compact(const std::vector<std::uint8_t>& keep) {
    std::size_t w = 0;
    for (std::size_t q = 0; q < ta.size(); ++q) {
      if (!keep[q]) continue;
      ta[w] = ta[q];
      tb[w] = tb[q];
      i[w] = i[q];
      j[w] = j[q];
      key[w] = key[q];
      params[w] = params[q];
      area[w] = area[q];
      nx[w] = nx[q];
      ny[w] = ny[q];
      vars[w] = vars[q];
      slip[w] = slip[q];
      fresh[w] = fresh[q];
      released[w] = released[q];
      ++w;
    }
    for (auto* v : {&ta, &tb}) v->resize(w);
    for (auto* v : {&i, &j}) v->resize(w);
    key.resize(w);
    params.resize(w);
    for (auto* v : {&area, &nx, &ny}) v->resize(w);
    vars.resize(w);
    slip.resize(w);
    fresh.resize(w);
    released.resize(w);
    for (auto* v : {&fx, &fy, &mi, &mj}) v->assign(w, 0.0);
  }
};

}  // namespace gbm
