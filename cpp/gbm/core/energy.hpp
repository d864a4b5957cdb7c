// Energy bookkeeping of a run.
#pragma once

#include "gbm/core/types.hpp"

namespace gbm {

/// Energies (J). kinetic and strain refer to the time of the last velocity update; the others
/// are totals since the start. Balance: kinetic + strain + dissipated_* − work_* ≈ const.
struct Energy {
  Real kinetic = 0.0;              ///< translational + rotational, time-centred velocities
  Real strain = 0.0;               ///< stored in contact springs (linear contacts and walls)
  Real strain_bond = 0.0;          ///< stored in intact parallel bonds
  Real strain_joint = 0.0;         ///< stored in smooth joints and flat joints
  Real work_boundary = 0.0;        ///< done on the particles by walls and prescribed velocities
  Real work_body = 0.0;            ///< done by gravity
  Real dissipated_damping = 0.0;   ///< removed by local damping
  Real dissipated_friction = 0.0;  ///< Coulomb slip of contacts and joints (and springs reset on
                                   ///< separation), net of the energy joints store by dilation
  Real dissipated_bond = 0.0;      ///< strain energy lost when bonds (parallel, smooth- or
                                   ///< flat-joint) failed
};

/// f(name, e.field...) for each energy, in the order of the checkpoint and the Python dict.
template <class F, class... E>
void visit_energy(F&& f, E&... e) {
  f("kinetic", e.kinetic...);
  f("strain", e.strain...);
  f("strain_bond", e.strain_bond...);
  f("strain_joint", e.strain_joint...);
  f("work_boundary", e.work_boundary...);
  f("work_body", e.work_body...);
  f("dissipated_damping", e.dissipated_damping...);
  f("dissipated_friction", e.dissipated_friction...);
  f("dissipated_bond", e.dissipated_bond...);
}

}  // namespace gbm
