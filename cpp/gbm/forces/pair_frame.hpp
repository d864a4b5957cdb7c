// The frame of a pair of discs: its centre line from particle i to particle j, the unit normal
// along it, and the fallback (1, 0) for coincident centres. Every force family and the list
// rebuild take their frames from here.
#pragma once

#include <cmath>

#include "gbm/core/state.hpp"
#include "gbm/core/types.hpp"

namespace gbm {

/// Centre line of a pair: x_j − x_i (m), its length d (m), unit normal n̂ = (x_j − x_i)/d.
struct PairFrame {
  Real dx, dy;  ///< m
  Real d;       ///< m
  Real nx, ny;  ///< –
};

/// The frame from the offset and its length, with one division (the hot loops' form: n̂ is
/// (dx, dy) × (1/d)).
inline PairFrame pair_frame(Real dx, Real dy, Real d) {
  const Real recip = 1.0 / d;  // formed even for d = 0 (then unused): a select, not a branch
  const Real inv_d = d > 0.0 ? recip : 0.0;
  return PairFrame{dx, dy, d, d > 0.0 ? dx * inv_d : 1.0, dy * inv_d};
}

/// The frame of rows i and j of the positions `px` ((N×2) row-major, m).
inline PairFrame pair_frame(const Real* px, Index i, Index j) {
  const Real dx = px[2 * j] - px[2 * i], dy = px[2 * j + 1] - px[2 * i + 1];
  return pair_frame(dx, dy, std::sqrt(dx * dx + dy * dy));
}

/// The contact point of a link on the centre line, mid-gap, x_c = x_i + (R_i + g/2) n̂, and its
/// lever arms from both centres (smooth and flat joints; the crack log places their cracks).
struct MidGapPoint {
  PairFrame f;
  Real rix, riy;  ///< m, x_c − x_i
  Real rjx, rjy;  ///< m, x_c − x_j
};

inline MidGapPoint mid_gap_point(const Real* px, const Real* pr, Index i, Index j) {
  MidGapPoint g;
  g.f = pair_frame(px, i, j);
  const Real ci = pr[i] + 0.5 * (g.f.d - pr[i] - pr[j]);
  g.rix = ci * g.f.nx;
  g.riy = ci * g.f.ny;
  g.rjx = g.rix - g.f.dx;
  g.rjy = g.riy - g.f.dy;
  return g;
}

/// The same frame in Eigen vectors, n̂ = (x_j − x_i)/d by division: for the stability bound and
/// the crack log, which are not in a hot loop. (It may differ from pair_frame's n̂ in the last
/// bit; each caller keeps one form, so results are reproducible bit for bit.)
struct CentreLine {
  Vec2 d;    ///< m, x_j − x_i
  Real len;  ///< m
  Vec2 n;    ///< unit normal from i to j
};

inline CentreLine centre_line(const ParticleState& p, Index i, Index j) {
  CentreLine c;
  c.d = (p.pos.row(j) - p.pos.row(i)).transpose();
  c.len = c.d.norm();
  c.n = c.len > 0.0 ? Vec2(c.d / c.len) : Vec2(1.0, 0.0);
  return c;
}

}  // namespace gbm
