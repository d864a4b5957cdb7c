// Parameters that stay fixed during a run (MuJoCo "model"). PFC parameter names in comments.
#pragma once

#include "gbm/core/errors.hpp"
#include "gbm/core/types.hpp"

namespace gbm {

/// PFC `linear` contact parameters: either direct stiffnesses (kn, ks) or the deformability
/// method (emod E*, kratio κ*), from which kn = A·E*/L, ks = kn/κ*, with A = 2·min(R1,R2)·t and
/// L = R1 + R2 for a disc pair, A = 2·R·t and L = R for a disc and a wall.
struct LinearParams {
  bool deformability = false;  ///< true: use emod/kratio; false: use kn/ks
  Real kn = 0.0;               ///< N/m, normal stiffness (direct)
  Real ks = 0.0;               ///< N/m, shear stiffness (direct)
  Real emod = 0.0;             ///< Pa, effective modulus E* (deformability)
  Real kratio = 0.0;           ///< –, κ* = kn/ks (deformability)
  Real fric = 0.0;             ///< –, Coulomb friction coefficient μ
};

/// Integration and detection settings.
struct Model {
  Real thickness = 1.0;         ///< m, out-of-plane thickness t of every disc
  Vec2 gravity = Vec2::Zero();  ///< m/s², body acceleration
  Real damping = 0.7;           ///< –, local (Cundall) damping coefficient α in [0, 1)
  Real safety = 0.8;            ///< –, automatic timestep = safety × stability limit
  Real timestep = 0.0;          ///< s, user timestep; 0 selects the automatic timestep
  Real skin = 0.0;              ///< m, Verlet skin; 0 selects 0.2 × the smallest radius
  bool track_energy = true;     ///< accumulate work and dissipation every step
  LinearParams linear;
};

/// f(name, m.field...) for every model parameter, in the order of the checkpoint.
template <class F, class... M>
void visit_model(F&& f, M&... m) {
  f("thickness", m.thickness...);
  f("gravity", m.gravity...);
  f("damping", m.damping...);
  f("safety", m.safety...);
  f("timestep", m.timestep...);
  f("skin", m.skin...);
  f("track_energy", m.track_energy...);
  f("linear/deformability", m.linear.deformability...);
  f("linear/kn", m.linear.kn...);
  f("linear/ks", m.linear.ks...);
  f("linear/emod", m.linear.emod...);
  f("linear/kratio", m.linear.kratio...);
  f("linear/fric", m.linear.fric...);
}

/// The rules on each parameter, shared by its setter and the checkpoint reader (InputError
/// names the field, the value and what is allowed).
inline void check_damping(Real alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    fail_input("damping = ", alpha, " is not allowed: local damping must lie in [0, 1)");
}

inline void check_safety(Real s) {
  if (!(s > 0.0 && s <= 1.0))
    fail_input("safety = ", s, " is not allowed: the timestep safety factor must lie in (0, 1]");
}

/// The linear contact parameters a run can use: kn > 0 and ks >= 0, or emod, kratio > 0.
inline void check_linear(const LinearParams& p) {
  if (p.deformability) {
    require_positive("emod", p.emod);
    require_positive("kratio", p.kratio);
  } else {
    require_positive("kn", p.kn);
    require_non_negative("ks", p.ks);
  }
  require_non_negative("fric", p.fric);
}

/// Every rule of every setter (for a model read from a file). The linear parameters may be
/// unset (all zero) in a simulation that has not stepped yet.
inline void check_model(const Model& m) {
  require_positive("thickness", m.thickness);
  require_finite("gravity x", m.gravity.x());
  require_finite("gravity y", m.gravity.y());
  check_damping(m.damping);
  check_safety(m.safety);
  require_non_negative("timestep", m.timestep);
  require_non_negative("skin", m.skin);
  for (const Real v : {m.linear.kn, m.linear.ks, m.linear.emod, m.linear.kratio, m.linear.fric})
    require_non_negative("linear contact parameter", v);
}

/// Normal and shear stiffness of a disc–disc linear contact (N/m).
inline void linear_pair_stiffness(const LinearParams& p, Real thickness, Real r1, Real r2, Real& kn,
                                  Real& ks) {
  if (p.deformability) {
    const Real rmin = r1 < r2 ? r1 : r2;
    kn = 2.0 * rmin * thickness * p.emod / (r1 + r2);
    ks = kn / p.kratio;
  } else {
    kn = p.kn;
    ks = p.ks;
  }
}

/// Normal and shear stiffness of a disc–wall linear contact (N/m): A = 2Rt, L = R.
inline void linear_wall_stiffness(const LinearParams& p, Real thickness, Real& kn, Real& ks) {
  if (p.deformability) {
    kn = 2.0 * thickness * p.emod;
    ks = kn / p.kratio;
  } else {
    kn = p.kn;
    ks = p.ks;
  }
}

}  // namespace gbm
