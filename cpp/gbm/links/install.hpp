// Installing links between tag pairs: parallel bonds inside grains, smooth joints across grain
// boundaries, flat joints in either. Every argument is checked before anything is installed
// (InputError names it).
#pragma once

#include <vector>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

/// Append parallel bonds between tags a[k] and b[k] with their parameters and pb_rmul; they
/// start unloaded at the current geometry. A pair may hold one bond, and not also a joint.
void install_parallel_bonds(const Model& model, State& state, const std::vector<Tag>& a,
                            const std::vector<Tag>& b, const std::vector<BondParams>& params,
                            const std::vector<Real>& rmul);

/// Append smooth joints between tags a[k] and b[k]: normal[k] is n̂_j (normalised here and
/// flipped to point from a's side to b's), bonded[k] 1 for sj_state 3, 0 for unbonded.
void install_smooth_joints(const Model& model, State& state, const std::vector<Tag>& a,
                           const std::vector<Tag>& b, const std::vector<JointParams>& params,
                           const std::vector<Real>& rmul, const std::vector<Vec2>& normal,
                           const std::vector<std::uint8_t>& bonded);

/// Append flat joints between tags a[k] and b[k]: n_elements[k] in [1, kMaxFlatElements],
/// R̄ = rmul[k]·min(R_a, R_b), installation gap gap0[k] ≥ 0 (m), bonded[k] 1 for every element
/// bonded (fj_state 3; needs gap0 = 0), 0 for none. They start unloaded at the current geometry.
/// A pair may hold one flat joint, and no bond or smooth joint besides.
void install_flat_joints(const Model& model, State& state, const std::vector<Tag>& a,
                         const std::vector<Tag>& b, const std::vector<FlatJointParams>& params,
                         const std::vector<std::int32_t>& n_elements, const std::vector<Real>& rmul,
                         const std::vector<Real>& gap0, const std::vector<std::uint8_t>& bonded);

/// Tag pairs (a < b) whose gap d − R_a − R_b is below `gap` (m) and that have no intact bond
/// and no joint yet: candidates for bonding.
void pairs_within_gap(const State& state, Real gap, std::vector<Tag>& a, std::vector<Tag>& b);

}  // namespace gbm
