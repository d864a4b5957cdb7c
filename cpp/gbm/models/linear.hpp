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
  static inline LinearUpdate update(Real overlap, Real shear_increment, Real fs_old, Real kn,
                                    Real ks, Real mu) {
    LinearUpdate u;
    if (!(overlap > 0.0)) return u;  // open: no force, history reset
    u.fn = kn * overlap;
    const Real trial = fs_old - ks * shear_increment;
    const Real limit = mu * u.fn;
    if (std::abs(trial) > limit) {
      u.fs = std::copysign(limit, trial);
      u.slip = true;
      // work put into the contact, −Δδs·(fs_old + fs)/2, minus the change of spring energy
      // (fs² − fs_old²)/(2ks): the energy lost to sliding (PFC's slip energy)
      if (ks > 0.0)
        u.dissipated =
            -0.5 * shear_increment * (fs_old + u.fs) - 0.5 * (u.fs * u.fs - fs_old * fs_old) / ks;
    } else {
      u.fs = trial;
    }
    return u;
  }

  /// Single-contact entry point for tests and analysis: same law, named arguments.
  static LinearUpdate single(Real overlap, Real shear_increment, Real fs_old, Real kn, Real ks,
                             Real mu) {
    return update(overlap, shear_increment, fs_old, kn, ks, mu);
  }

  /// Strain energy stored in the springs, J.
  static inline Real energy(Real fn, Real fs, Real kn, Real ks) {
    Real e = 0.0;
    if (kn > 0.0) e += 0.5 * fn * fn / kn;
    if (ks > 0.0) e += 0.5 * fs * fs / ks;
    return e;
  }
};

}  // namespace gbm
