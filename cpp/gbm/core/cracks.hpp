// Crack events: one per bond or joint failure.
#pragma once

#include <cstdint>

#include "gbm/core/types.hpp"

namespace gbm {

enum CrackFamily : std::uint8_t { kParallelBond = 0, kSmoothJoint = 1 };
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

}  // namespace gbm
