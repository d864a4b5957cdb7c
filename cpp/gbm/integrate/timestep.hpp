// Stability limit of the explicit integrator from a Gershgorin bound on the stiffness.
//
// For undamped linear springs, central differences are stable while Δt < 2/ω_max, where ω_max² is
// the largest eigenvalue of M⁻¹K. Every spring adds k·b·bᵀ to K (b: its displacement vector over
// the DOFs (x, y, θ) of both bodies). With b̃ = M^(-1/2)·b, each row r of M^(-1/2)KM^(-1/2) has an
// absolute row sum ≤ Σ_springs k·|b̃_r|·‖b̃‖₁, and by Gershgorin ω_max² ≤ max_r of that sum. So
// 2/√(max row sum) is a lower bound of the true critical timestep: exact for a 1D chain, about
// 15 % below the true value for a hexagonal lattice (docs/theory.md).
#pragma once

#include <vector>

#include "gbm/core/state.hpp"

namespace gbm {

class StiffnessBound {
 public:
  /// Start over for the current particles (fixed DOFs are prescribed and excluded).
  void reset(const ParticleState& p);
  /// Start over as if every disc had unit mass and the inertia of a unit-mass disc of its radius
  /// (I = R²/2 kg·m²): each row is then its DOF's stiffness in N/m, what density scaling reads.
  void reset_unit_masses(const ParticleState& p);

  /// A disc–disc spring set: normal kn, shear ks (N/m), rotational kr (N·m/rad, bonds only), along
  /// unit normal n from i to j, with shear moment arms ai, aj (m).
  void add_pair(Index i, Index j, const Vec2& n, Real kn, Real ks, Real kr, Real ai, Real aj);

  /// One spring of stiffness k (N/m) along unit direction e between i and j, acting at a point
  /// with lever arms arm_i = (r_i × e)·ẑ and arm_j (m), r = contact point − centre.
  void add_spring(Index i, Index j, const Vec2& e, Real k, Real arm_i, Real arm_j);

  /// A disc–wall spring set (the wall is rigid and kinematic), normal n, shear arm a.
  void add_wall(Index i, const Vec2& n, Real kn, Real ks, Real a);

  /// 2/√(max row sum) (s); +∞ when no spring was added.
  Real limit() const;

  /// (3N) the row sums, DOFs (x, y, θ) of each particle in turn: s⁻², or N/m after
  /// reset_unit_masses.
  const std::vector<Real>& rows() const { return row_; }

 private:
  const ParticleState* p_ = nullptr;
  std::vector<Real> row_;       ///< (3N) Gershgorin row sums, s⁻²
  std::vector<Real> inv_sqrt_;  ///< (3N) 1/√m (translation) or 1/√I (rotation), 0 when fixed
};

}  // namespace gbm
