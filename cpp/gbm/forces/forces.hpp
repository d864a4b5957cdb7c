// The force phase of a step, one pass per family, each in its own file: linear contacts,
// parallel bonds, smooth joints, flat joints, then the gather of every particle's resultant and the
// walls. Each pass writes its links' forces into their own slots (thread-safe, deterministic); the
// gather sums them per particle in a fixed order.
#pragma once

#include <array>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

/// What one family's pass adds to the energy bookkeeping (J) and how many links failed in it.
struct FamilyTotals {
  Real strain = 0.0;      ///< stored in the family's springs after the pass
  Real dissipated = 0.0;  ///< lost to slip (friction) during the pass
  Real released = 0.0;    ///< strain energy of the links that failed in the pass
  Index failed = 0;       ///< links that failed in the pass (each is logged as a crack)
};

/// Family 1 (linear contacts, forces/linear_contacts.cpp). dt: the step the shear increments
/// span (0 for a refresh).
FamilyTotals linear_contact_forces(const Model& model, State& state, Workspace& work, Real dt,
                                   int threads);

/// Family 2 (parallel bonds, forces/parallel_bonds.cpp); a failed bond carries no force and
/// waits for compaction.
FamilyTotals parallel_bond_forces(const Model& model, State& state, Workspace& work, Real dt,
                                  int threads);
/// The crack events of the bonds that failed in the last pass.
void log_bond_cracks(State& state);

/// Family 3 (smooth joints, forces/smooth_joints.cpp).
FamilyTotals smooth_joint_forces(const Model& model, State& state, Workspace& work, Real dt,
                                 int threads);
/// The crack events of the joints whose bond failed in the last pass.
void log_joint_cracks(State& state);

/// Family 4 (flat joints, forces/flat_joints.cpp).
FamilyTotals flat_joint_forces(const Model& model, State& state, Workspace& work, Real dt,
                               int threads);
/// The crack events of the flat-joint elements that broke in the last pass (one per element).
void log_flat_joint_cracks(State& state);

/// Where the gather finds one family's link forces: the CSR adjacency of its pair table
/// (start (N + 1), adj (2P) entries 2p + side) and its per-link force on j and moments on i, j.
struct GatherSource {
  const Index* start;
  const Index* adj;
  const Real *fx, *fy, *mi, *mj;
  bool empty;  ///< no links: the gather skips the family (and its offsets' memory traffic)
};

/// The families the gather sums, in this order: linear contacts, parallel bonds, smooth joints,
/// flat joints
/// (a new family adds its source here, in Simulation::compute_forces and in gather.cpp).
constexpr int kGatherSources = 4;
using GatherSources = std::array<GatherSource, kGatherSources>;

/// Every particle's resultant force and moment (gravity, then each source in order, links in
/// ascending order); returns the largest row with a non-finite resultant, −1 for none.
Index gather_forces(const Model& model, ParticleState& particles, const GatherSources& sources,
                    int threads);

/// Disc–wall contacts (forces/walls.cpp), serial and in table order; adds to the resultants
/// after the gather, and sums each wall's force, stiffness and contact count.
FamilyTotals wall_forces(const Model& model, State& state, Real dt);

}  // namespace gbm
