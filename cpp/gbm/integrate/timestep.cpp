#include "gbm/integrate/timestep.hpp"

#include <cmath>
#include <limits>

namespace gbm {

void StiffnessBound::reset(const ParticleState& p) {
  p_ = &p;
  const Index n = p.size();
  row_.assign(3 * static_cast<std::size_t>(n), 0.0);
  inv_sqrt_.resize(3 * static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) {
    const Real im = 1.0 / std::sqrt(p.mass[k]);
    inv_sqrt_[3 * k + 0] = (p.fixity[k] & kFixVx) ? 0.0 : im;
    inv_sqrt_[3 * k + 1] = (p.fixity[k] & kFixVy) ? 0.0 : im;
    inv_sqrt_[3 * k + 2] = (p.fixity[k] & kFixSpin) ? 0.0 : 1.0 / std::sqrt(p.inertia[k]);
  }
}

void StiffnessBound::reset_unit_masses(const ParticleState& p) {
  reset(p);
  const Index n = p.size();
  for (Index k = 0; k < n; ++k) {
    // a unit-mass disc's 1/√I = √2/R: the rotation's lever arms are weighed in radii, so every
    // row is in N/m and the rows of discs of any size compare
    if (inv_sqrt_[3 * k + 0] > 0.0) inv_sqrt_[3 * k + 0] = 1.0;
    if (inv_sqrt_[3 * k + 1] > 0.0) inv_sqrt_[3 * k + 1] = 1.0;
    if (inv_sqrt_[3 * k + 2] > 0.0) inv_sqrt_[3 * k + 2] = std::sqrt(2.0) / p.radius[k];
  }
}

namespace {
// Add k·|b̃_r|·‖b̃‖₁ to the rows of the DOFs in `dof` (b̃ = scaled displacement vector).
template <int D>
inline void accumulate_spring(std::vector<Real>& row, const std::vector<Real>& inv_sqrt,
                              const std::size_t (&dof)[D], const Real (&b)[D], Real k) {
  if (!(k > 0.0)) return;
  Real bt[D];
  Real norm1 = 0.0;
  for (int r = 0; r < D; ++r) {
    bt[r] = std::abs(b[r]) * inv_sqrt[dof[r]];
    norm1 += bt[r];
  }
  for (int r = 0; r < D; ++r) row[dof[r]] += k * bt[r] * norm1;
}
}  // namespace

void StiffnessBound::add_pair(Index i, Index j, const Vec2& n, Real kn, Real ks, Real kr, Real ai,
                              Real aj) {
  const std::size_t dof[6] = {3u * i, 3u * i + 1, 3u * i + 2, 3u * j, 3u * j + 1, 3u * j + 2};
  const Real bn[6] = {n.x(), n.y(), 0.0, n.x(), n.y(), 0.0};
  const Real bs[6] = {n.y(), n.x(), ai, n.y(), n.x(), aj};  // |t̂| components are |n_y|, |n_x|
  const Real br[6] = {0.0, 0.0, 1.0, 0.0, 0.0, 1.0};
  accumulate_spring<6>(row_, inv_sqrt_, dof, bn, kn);
  accumulate_spring<6>(row_, inv_sqrt_, dof, bs, ks);
  accumulate_spring<6>(row_, inv_sqrt_, dof, br, kr);
}

void StiffnessBound::add_spring(Index i, Index j, const Vec2& e, Real k, Real arm_i, Real arm_j) {
  const std::size_t dof[6] = {3u * i, 3u * i + 1, 3u * i + 2, 3u * j, 3u * j + 1, 3u * j + 2};
  const Real b[6] = {e.x(), e.y(), arm_i, e.x(), e.y(), arm_j};
  accumulate_spring<6>(row_, inv_sqrt_, dof, b, k);
}

void StiffnessBound::add_wall(Index i, const Vec2& n, Real kn, Real ks, Real a) {
  const std::size_t dof[3] = {3u * i, 3u * i + 1, 3u * i + 2};
  const Real bn[3] = {n.x(), n.y(), 0.0};
  const Real bs[3] = {n.y(), n.x(), a};
  accumulate_spring<3>(row_, inv_sqrt_, dof, bn, kn);
  accumulate_spring<3>(row_, inv_sqrt_, dof, bs, ks);
}

Real StiffnessBound::limit() const {
  Real m = 0.0;
  for (Real r : row_) m = r > m ? r : m;
  if (!(m > 0.0)) return std::numeric_limits<Real>::infinity();
  return 2.0 / std::sqrt(m);
}

}  // namespace gbm
