// What a Simulation holds besides its Model: the State (every value the next step reads, the
// checkpoint's content) and the Workspace (scratch a step rebuilds as it goes: never saved).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "gbm/bonds/bond_table.hpp"
#include "gbm/contacts/contact_table.hpp"
#include "gbm/contacts/neighbor_list.hpp"
#include "gbm/core/cracks.hpp"
#include "gbm/core/energy.hpp"
#include "gbm/core/state.hpp"
#include "gbm/flat_joints/flat_joint_table.hpp"
#include "gbm/integrate/timestep.hpp"
#include "gbm/joints/joint_table.hpp"
#include "gbm/walls/wall.hpp"

namespace gbm {

/// Time and step bookkeeping, and the flags that say what is current.
struct Clock {
  std::int64_t step = 0;
  Real time = 0.0;                        ///< s
  Real dt = 0.0;                          ///< s, timestep in use
  Real dt_prev = 0.0;                     ///< s, timestep of the previous drift (0 at first)
  Real dt_limit = 0.0;                    ///< s, stability limit at the last rebuild
  Real max_disp = 0.0;                    ///< m, largest displacement since the last build
  std::int64_t n_rebuilds = 0;            ///< neighbour-list rebuilds so far
  std::int64_t timestep_exceedances = 0;  ///< rebuilds where a fixed Δt exceeded the limit
  Real max_timestep_ratio = 0.0;          ///< largest fixed Δt / limit seen
  Real strain_pending = 0.0;              ///< J, contact strain energy of the last forces
  Real strain_bond_pending = 0.0;         ///< J, bond strain energy of the last forces
  Real strain_joint_pending = 0.0;        ///< J, smooth- and flat-joint strain energy
  bool lists_valid = false;               ///< the neighbour lists match the particles
  bool forces_valid = false;              ///< the forces match the state
};

/// f(name, c.field...) for each clock value, in the order of the checkpoint.
template <class F, class... C>
void visit_clock(F&& f, C&... c) {
  f("step", c.step...);
  f("time", c.time...);
  f("dt", c.dt...);
  f("dt_prev", c.dt_prev...);
  f("dt_limit", c.dt_limit...);
  f("max_disp", c.max_disp...);
  f("n_rebuilds", c.n_rebuilds...);
  f("timestep_exceedances", c.timestep_exceedances...);
  f("max_timestep_ratio", c.max_timestep_ratio...);
  f("strain_pending", c.strain_pending...);
  f("strain_bond_pending", c.strain_bond_pending...);
  f("strain_joint_pending", c.strain_joint_pending...);
  f("lists_valid", c.lists_valid...);
  f("forces_valid", c.forces_valid...);
}

/// Everything a step depends on that changes during a run (MuJoCo's mjData).
struct State {
  ParticleState particles;
  std::vector<Wall> walls;
  ContactTable contacts;
  WallContactTable wall_contacts;
  BondTable bonds;
  JointTable joints;
  FlatJointTable flat_joints;
  std::vector<CrackEvent> cracks;
  Energy energy;
  Clock clock;
  Vec2Array pos_at_build;  ///< (N×2) m, positions at the last list build (for the skin check)
};

/// Per-chunk partial sums of one reduction (fixed chunks: bit-identical for any thread count).
using ChunkSums = std::vector<Real>;

/// Scratch of a step: rebuilt as it is used, never part of a checkpoint.
struct Workspace {
  CellGrid grid;                                        ///< cell list of the last build
  StiffnessBound bound;                                 ///< Gershgorin rows of the last build
  std::vector<std::pair<std::uint64_t, Real>> history;  ///< (key, fs) of loaded contacts
  std::vector<std::uint8_t> keep;                       ///< compaction mask of a link table
  ChunkSums sum_a, sum_b, sum_c, sum_d;                 ///< contact and integration sums
  ChunkSums fire_sums;  ///< FIRE's five sums per chunk (gbm/integrate/fire.cpp), chunk-major
  ChunkSums bond_strain, bond_lost;                ///< bond loop sums
  ChunkSums joint_strain, joint_slip, joint_lost;  ///< joint loop sums
  ChunkSums flat_strain, flat_slip, flat_lost;     ///< flat-joint loop sums
};

}  // namespace gbm
