// The integration phase of a step: velocity Verlet (leapfrog) with local damping, and the wall
// servos that set the walls' velocities before they move.
#pragma once

#include <vector>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

/// Kick the velocities to t + Δt/2 with the forces of t (local damping on each component),
/// drift the positions and walls to t + Δt; fixed components keep their velocity. Tracks the
/// energies and the largest displacement since the last build. Throws SimulationError on a
/// non-finite position or velocity (before any wall moves).
void integrate(const Model& model, State& state, Workspace& work, Real dt, int threads);

/// Servo walls (PFC `wall servo`): each one's normal velocity from the gap between its target
/// force and the force the particles push it with at t (gbm::Wall documents the law).
void update_servos(std::vector<Wall>& walls, Real dt);

}  // namespace gbm
