// PFC `linear` contact law (lin_mode 0, absolute normal force): no tension, Coulomb slip.
#pragma once

#include <cmath>

#include "gbm/core/types.hpp"

namespace gbm {

/// Result of one linear-contact update. Forces in the contact frame (n̂ from body 1 to body 2,
/// t̂ = ẑ × n̂); fn > 0 is compression; the force on body 2 is fn·n̂ + fs·t̂.
struct LinearUpdate {
  Real fn = 0.0;          ///< N, normal force
  Real fs = 0.0;          ///< N, shear force after the Coulomb limit (the new history)
  bool slip = false;      ///< the Coulomb limit was reached
  Real dissipated = 0.0;  ///< J, work done against friction during this increment
};

/// Linear contact evaluator. Parameters per contact (kn, ks in N/m; mu dimensionless).
struct LinearEvaluator {
  /// overlap: m (> 0 in contact); shear_increment: Δδs = v_rel·t̂·Δt, m; fs_old: N.
  /// Branch-free (each select forms both sides and keeps one), so that the contact loop that
  /// inlines it vectorises (forces/linear_contacts.cpp).
  static inline LinearUpdate update(Real overlap, Real shear_increment, Real fs_old, Real kn,
                                    Real ks, Real mu) {
    const bool pressed = overlap > 0.0;  // open: no force, history reset
    const Real fn = kn * overlap;
    const Real trial = fs_old - ks * shear_increment;
    const Real limit = mu * fn;
    const bool slip = std::abs(trial) > limit;
    const Real fs = slip ? std::copysign(limit, trial) : trial;
    // work put into the contact, −Δδs·(fs_old + fs)/2, minus the change of spring energy
    // (fs² − fs_old²)/(2ks): the energy lost to sliding (PFC's slip energy)
    const Real slip_loss =
        -0.5 * shear_increment * (fs_old + fs) - 0.5 * (fs * fs - fs_old * fs_old) / ks;
    const Real with_spring = ks > 0.0 ? slip_loss : 0.0;
    const Real lost = slip ? with_spring : 0.0;
    LinearUpdate u;
    u.fn = pressed ? fn : 0.0;
    u.fs = pressed ? fs : 0.0;
    u.slip = pressed & slip;
    u.dissipated = pressed ? lost : 0.0;
    return u;
  }

  /// Single-contact entry point for tests and analysis: same law, named arguments.
  static LinearUpdate single(Real overlap, Real shear_increment, Real fs_old, Real kn, Real ks,
                             Real mu) {
    return update(overlap, shear_increment, fs_old, kn, ks, mu);
  }

  /// Strain energy stored in the springs, J (branch-free as update()).
  static inline Real energy(Real fn, Real fs, Real kn, Real ks) {
    const Real normal = 0.5 * fn * fn / kn, shear = 0.5 * fs * fs / ks;
    const Real e = kn > 0.0 ? normal : 0.0;
    return ks > 0.0 ? e + shear : e;
  }
};

}  // namespace gbm
