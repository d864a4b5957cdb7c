// Space-filling-curve order of the particle rows (for cache locality of every loop).
#pragma once

#include <vector>

#include "gbm/core/state.hpp"

namespace gbm {

/// The rows of `p` in Morton (Z-order) order of cells of one largest diameter, ties in tag
/// order: a permutation for ParticleState::permute that depends on positions and tags only.
/// Empty when the extent is not finite (coordinates near ±1e308: no meaningful order).
std::vector<Index> morton_order(const ParticleState& p);

}  // namespace gbm
