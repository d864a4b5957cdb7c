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
};

}  // namespace gbm
