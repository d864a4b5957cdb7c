// Straight (infinite) walls: a point, a unit normal pointing to the particle side, a velocity.
#pragma once

#include "gbm/core/types.hpp"

namespace gbm {

struct Wall {
  Vec2 point = Vec2::Zero();     ///< m, a point on the wall line (moves with the wall)
  Vec2 normal = Vec2(0.0, 1.0);  ///< –, unit normal pointing towards the particles
  Vec2 velocity = Vec2::Zero();  ///< m/s, prescribed (kinematic) velocity
  Real fric = 0.0;               ///< –, disc–wall friction coefficient (platens: 0)
  Vec2 force = Vec2::Zero();     ///< N, force the particles exert on the wall at t
  Real contact_stiffness = 0.0;  ///< N/m, Σ kn of the wall's active contacts at t (for servos)
  int n_active = 0;              ///< number of active disc–wall contacts at t
  Vec2 moved = Vec2::Zero();     ///< m, displacement since the last neighbour-list build

  /// Servo (PFC `wall servo`): when on, the velocity along the normal is set every step to
  /// v_n = G (F_target − F_push), G = gain/(K_c Δt), |v_n| ≤ servo_vmax, where F_push = −force·n̂
  /// is how hard the particles push the wall back and K_c = contact_stiffness. The tangential
  /// velocity is kept.
  bool servo = false;
  Real servo_force = 0.0;  ///< N, target F_push (σ_target × contact length × thickness)
  Real servo_gain = 0.5;   ///< –, α in G = α/(K_c Δt); below 1 for a stable servo
  Real servo_vmax = 0.0;   ///< m/s, speed cap (also the approach speed with no contact)
};

/// f(name, w.field...) for every field of one or several walls, in the order of the checkpoint.
template <class F, class... W>
void visit_wall_fields(F&& f, W&... w) {
  f("point", w.point...);
  f("normal", w.normal...);
  f("velocity", w.velocity...);
  f("fric", w.fric...);
  f("force", w.force...);
  f("contact_stiffness", w.contact_stiffness...);
  f("n_active", w.n_active...);
  f("moved", w.moved...);
  f("servo", w.servo...);
  f("servo_force", w.servo_force...);
  f("servo_gain", w.servo_gain...);
  f("servo_vmax", w.servo_vmax...);
}

}  // namespace gbm
