// PFC `smoothjoint` (2D, small strain): an elastic interface along a fixed joint plane, bonded
// until tension or shear failure, then frictional with dilation. No moment.
#pragma once

#include <cmath>

#include "gbm/core/types.hpp"

namespace gbm {

/// Parameters of one smooth joint (PFC names in brackets). Stiffnesses are per unit area.
struct JointParams {
  Real kn = 0.0;      ///< Pa/m [sj_kn]
  Real ks = 0.0;      ///< Pa/m [sj_ks]
  Real fric = 0.0;    ///< –, sliding friction coefficient μ [sj_fric]
  Real tan_da = 0.0;  ///< –, tan ψ of the dilation angle [sj_da]
  Real ten = 0.0;     ///< Pa, tensile strength σc [sj_ten]
  Real coh = 0.0;     ///< Pa, cohesion c [sj_coh]
  Real tan_fa = 0.0;  ///< –, tan φ of the bond friction angle [sj_fa]
};

/// PFC sj_state codes: 0 never bonded, 1 bond broke in tension, 2 in shear, 3 bonded. States 0–2
/// behave alike (unbonded: no tension, Coulomb slip with dilation).
enum JointState : std::uint8_t {
  kJointUnbonded = 0,
  kJointBrokeTension = 1,
  kJointBrokeShear = 2,
  kJointBonded = 3
};

/// State of one joint between steps.
struct JointVars {
  Real un = 0.0;        ///< m, accumulated normal closure since installation (closing +)
  Real dilation = 0.0;  ///< m, accumulated dilation (adds to the closure: F_n = k_n A (u_n + dil))
  Real fn = 0.0;        ///< N, normal force (compression +)
  Real fs = 0.0;        ///< N, shear force along ŝ = ẑ × n̂_j on the surface-2 body
  std::uint8_t state = kJointBonded;
};

/// f(name, p.field...) for each joint parameter (checkpoint columns, in PFC's names).
template <class F, class... P>
void visit_joint_params(F&& f, P&... p) {
  f("sj_kn", p.kn...);
  f("sj_ks", p.ks...);
  f("sj_fric", p.fric...);
  f("tan_sj_da", p.tan_da...);
  f("sj_ten", p.ten...);
  f("sj_coh", p.coh...);
  f("tan_sj_fa", p.tan_fa...);
}

template <class F, class... V>
void visit_joint_vars(F&& f, V&... v) {
  f("un", v.un...);
  f("dilation", v.dilation...);
  f("fn", v.fn...);
  f("fs", v.fs...);
  f("state", v.state...);
}

struct JointUpdate {
  JointVars v;                  ///< after the update
  bool failed = false;          ///< the bond broke in this update (state tells the mode)
  bool slip = false;            ///< the Coulomb limit was reached
  Real released = 0.0;          ///< J, strain energy lost by the failure (failed only)
  Real dissipated = 0.0;        ///< J, slip energy of an unbonded joint in this update
  Real sigma = 0.0, tau = 0.0;  ///< Pa, normal (compression +) and shear stress of the trial
};

struct SmoothJointEvaluator {
  /// dun: closure increment −Δu·n̂_j (m); dus: shear increment Δu·ŝ (m), where Δu is the motion
  /// of surface 2 relative to surface 1 at the contact point over the step; area A (m²).
  ///
  /// The normal force is absolute in the accumulated closure, F_n = k_n A (u_n + dil), so a joint
  /// that opens and recloses picks up compression where it left it (an incremental F_n would
  /// drift after every clamp at zero).
  static inline JointUpdate update(Real dun, Real dus, const JointVars& old, const JointParams& p,
                                   Real area) {
    JointUpdate u;
    JointVars& v = u.v;
    v = old;
    v.un += dun;
    const Real kna = p.kn * area, ksa = p.ks * area;
    Real fs_trial = old.fs - ksa * dus;
    if (v.state == kJointBonded) {
      v.fn = kna * (v.un + v.dilation);
      u.sigma = v.fn / area;
      u.tau = std::abs(fs_trial) / area;
      // strict: a bond with zero strength holds until it is loaded at all
      if (-u.sigma > p.ten) {
        v.state = kJointBrokeTension;
      } else if (u.tau > p.coh + u.sigma * p.tan_fa) {
        v.state = kJointBrokeShear;
      } else {
        v.fs = fs_trial;
        return u;
      }
      u.failed = true;
      u.released = energy(v.fn, fs_trial, p, area);  // the unbonded forces are subtracted below
    }
    // unbonded: no tension; Coulomb limit on the shear force, with dilation while slipping
    const Real fn_open = kna * (v.un + v.dilation);
    if (!(fn_open > 0.0)) {
      v.fn = v.fs = 0.0;
      if (!u.failed) u.dissipated = shear_work(dus, old.fs, 0.0) + spring(old.fs, ksa);
      return u;
    }
    v.fn = fn_open;
    const Real limit = p.fric * v.fn;
    if (std::abs(fs_trial) > limit) {
      u.slip = true;
      const Real excess = std::abs(fs_trial) - limit;  // plastic shear displacement × k_s A
      v.fs = std::copysign(limit, fs_trial);
      // The drop from the bond's shear force to the Coulomb limit at a shear break releases the
      // bond's elastic energy; it is not sliding over asperities, so it does not dilate.
      if (p.tan_da > 0.0 && ksa > 0.0 && !u.failed) {
        const Real ddil = excess / ksa * p.tan_da;
        const Real fn0 = v.fn;
        v.dilation += ddil;
        v.fn = kna * (v.un + v.dilation);
        // dilation loads the normal spring without relative motion: that energy comes out of the
        // slip work (Mas Ivars et al. 2011), so it is taken off the dissipation
        u.dissipated -= spring(v.fn, kna) - spring(fn0, kna);
      }
      if (!u.failed)
        u.dissipated += shear_work(dus, old.fs, v.fs) - (spring(v.fs, ksa) - spring(old.fs, ksa));
    } else {
      v.fs = fs_trial;
    }
    if (u.failed) u.released -= energy(v.fn, v.fs, p, area);
    return u;
  }

  /// ½F_n²/(k_n A) + ½F_s²/(k_s A), J.
  static inline Real energy(Real fn, Real fs, const JointParams& p, Real area) {
    return spring(fn, p.kn * area) + spring(fs, p.ks * area);
  }

 private:
  static inline Real spring(Real f, Real k) { return k > 0.0 ? 0.5 * f * f / k : 0.0; }
  // work put into the shear spring over the increment (trapezoid): −Δδs (F_s,old + F_s)/2
  static inline Real shear_work(Real dus, Real fs_old, Real fs_new) {
    return -0.5 * dus * (fs_old + fs_new);
  }
};

}  // namespace gbm
