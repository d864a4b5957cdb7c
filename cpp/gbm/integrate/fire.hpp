// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gähler, Moseler & Gumbsch 2006,
// Phys. Rev. Lett. 97, 170201), as a velocity rule applied after each step of a minimisation:
// the velocities turn towards the forces while the power F·v is positive, and stop dead the
// step it turns negative. Whether it reaches a static equilibrium in fewer steps than local
// damping depends on the scene (bench/RESULTS.md, "FIRE for the stress stage").
#pragma once

#include "gbm/engine_state.hpp"

namespace gbm {

/// The FIRE rule's constants (Bitzek et al. 2006, Table I) and its state between steps. FIRE's
/// Δt_max is the engine's own timestep (already a safety fraction of the stability limit), so
/// the timestep is kept as a factor of it: halved at each stop (not below dt_factor_min, FIRE
/// 2.0's Δt_min of Guénolé et al. 2020), grown by f_inc after n_min steps of positive power,
/// never above 1. The halving is needed, not a tuning: a stop zeroes the velocities, and a step
/// from rest is gradient descent, x ← x + (F/m)·h·Δt with h the kick (1.5Δt right after a
/// halving, the leapfrog's mean of two half-steps), stable only for k·h·Δt/m < 2, where the
/// leapfrog's own bound is kΔt²/m < 4 (the disc between two walls of tests/cpp/test_fire.cpp
/// diverged at the engine's timestep before the halving was added).
struct FireControl {
  Real alpha_start = 0.1;     ///< –, mixing weight after each stop
  Real f_alpha = 0.99;        ///< –, the weight's factor per step of positive power
  Real f_inc = 1.1;           ///< –, the timestep factor's growth per step past n_min
  Real f_dec = 0.5;           ///< –, the timestep factor's cut at a stop
  Real dt_factor_min = 0.02;  ///< –, the factor's floor
  int n_min = 5;              ///< steps of positive power before the weight shrinks, Δt grows
  Real alpha = 0.1;           ///< –, the current mixing weight
  Real dt_factor = 1.0;       ///< –, the timestep as a fraction of the engine's, in (0, 1]
  int n_positive = 0;         ///< steps of positive power since the last stop
};

/// After a step (velocities at t + Δt/2, forces at t + Δt): P = Σ F·v + M·ω over the free
/// components. P > 0: v ← (1 − α) v + α |v| F̂ and ω ← (1 − α) ω + α |ω| M̂ (each norm over
/// its own free components: the units differ); else every free velocity and spin is zeroed, α
/// restarts and the timestep factor is cut. The kinetic energy the rule removes is not booked:
/// while a minimisation runs, the energy balance does not close (a run after it books as
/// before). Sums in fixed chunks, so the result is the same for any thread count.
void fire_update(ParticleState& particles, Workspace& work, FireControl& fire, int threads);

}  // namespace gbm
