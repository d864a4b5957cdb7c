// Crack events: one per bond or smooth-joint failure, one per flat-joint element that breaks.
#pragma once

#include <cstdint>

#include "gbm/core/types.hpp"

namespace gbm {

/// Which kind of link failed: a parallel bond (inside a grain), a smooth joint (a grain
/// boundary) or one element of a flat joint (either, as the rock file chooses). The values are the
/// `family` column of the crack log.
enum CrackFamily : std::uint8_t { kParallelBond = 0, kSmoothJoint = 1, kFlatJoint = 2 };
/// How it failed (the `mode` column): tension or shear, as PFC's pb_state and sj_state 1 and 2.
enum CrackMode : std::uint8_t { kTension = 1, kShear = 2 };

struct CrackEvent {
  std::int64_t step = 0;
  Real time = 0.0;           ///< s
  Real x = 0.0, y = 0.0;     ///< m, contact point
  Tag tag_a = 0, tag_b = 0;  ///< the two particles
  std::uint8_t family = kParallelBond;
  std::uint8_t mode = kTension;
  Real angle = 0.0;  ///< rad in [0, π): direction of the crack line from the x axis
  std::int32_t grain_a = -1, grain_b = -1, mineral_a = -1, mineral_b = -1;
  Real energy = 0.0;  ///< J, strain energy released by the failure
};

/// The crack log's columns: f(name, e.field...) for each field of one or several events, in the
/// order of the Python dict and the checkpoint.
template <class F, class... E>
void visit_crack_fields(F&& f, E&... e) {
  f("step", e.step...);
  f("time", e.time...);
  f("x", e.x...);
  f("y", e.y...);
  f("tag_a", e.tag_a...);
  f("tag_b", e.tag_b...);
  f("family", e.family...);
  f("mode", e.mode...);
  f("angle", e.angle...);
  f("grain_a", e.grain_a...);
  f("grain_b", e.grain_b...);
  f("mineral_a", e.mineral_a...);
  f("mineral_b", e.mineral_b...);
  f("energy", e.energy...);
}

}  // namespace gbm
