// PFC `linearpbond` bond part (2D): incremental force and moment, strength checks.
#pragma once

#include <cmath>

#include "gbm/core/types.hpp"

namespace gbm {

/// Parameters of one parallel bond (PFC names in brackets). Stiffnesses are per unit area.
struct BondParams {
  Real kn = 0.0;      ///< Pa/m [pb_kn]
  Real ks = 0.0;      ///< Pa/m [pb_ks]
  Real ten = 0.0;     ///< Pa, tensile strength σ̄c [pb_ten]
  Real coh = 0.0;     ///< Pa, cohesion c̄ [pb_coh]
  Real tan_fa = 0.0;  ///< –, tan φ̄ of the friction angle [pb_fa]
  Real mcf = 1.0;     ///< –, moment-contribution factor β̄ [pb_mcf]
};

/// Cross-section of a 2D bond: R̄ = λ̄·min(R1, R2), Ā = 2R̄t, Ī = (2/3)R̄³t.
struct BondSection {
  Real radius = 0.0;   ///< m
  Real area = 0.0;     ///< m²
  Real inertia = 0.0;  ///< m⁴
  static BondSection of(Real rmul, Real r1, Real r2, Real thickness) {
    BondSection s;
    s.radius = rmul * (r1 < r2 ? r1 : r2);
    s.area = 2.0 * s.radius * thickness;
    s.inertia = 2.0 / 3.0 * s.radius * s.radius * s.radius * thickness;
    return s;
  }
};

/// f(name, p.field...) for each bond parameter (checkpoint columns, in PFC's names).
template <class F, class... P>
void visit_bond_params(F&& f, P&... p) {
  f("pb_kn", p.kn...);
  f("pb_ks", p.ks...);
  f("pb_ten", p.ten...);
  f("pb_coh", p.coh...);
  f("tan_pb_fa", p.tan_fa...);
  f("pb_mcf", p.mcf...);
}

template <class F, class... S>
void visit_bond_section(F&& f, S&... s) {
  f("radius", s.radius...);
  f("area", s.area...);
  f("inertia", s.inertia...);
}

/// PFC pb_state codes.
enum BondState : std::uint8_t { kBrokeTension = 1, kBrokeShear = 2, kBonded = 3 };

struct BondUpdate {
  Real fn = 0.0, fs = 0.0, m = 0.0;  ///< N, N, N·m after the update (0 once broken)
  Real sigma = 0.0;  ///< Pa, max tensile stress −F̄n/Ā + β̄|M̄|R̄/Ī (before a break)
  Real tau = 0.0;    ///< Pa, shear stress |F̄s|/Ā (before a break)
  Real shear_strength = 0.0;  ///< Pa, c̄ − tan φ̄·min(σn, σ̄c)
  Real energy = 0.0;  ///< J, strain energy before the update's break (update(): only on a break)
  std::uint8_t state = kBonded;
};

struct ParallelBondEvaluator {
  /// dn: normal displacement increment (opening +), ds: shear increment along t̂, dtheta: relative
  /// rotation increment (θ_j − θ_i), all over one step. Tension is checked before shear.
  static inline BondUpdate update(Real dn, Real ds, Real dtheta, Real fn, Real fs, Real m,
                                  const BondParams& p, const BondSection& s) {
    BondUpdate u;
    u.fn = fn - p.kn * s.area * dn;
    u.fs = fs - p.ks * s.area * ds;
    u.m = m - p.kn * s.inertia * dtheta;
    const Real sigma_n = -u.fn / s.area;  // tension positive
    u.sigma = sigma_n + p.mcf * std::abs(u.m) * s.radius / s.inertia;
    u.tau = std::abs(u.fs) / s.area;
    u.shear_strength = p.coh - p.tan_fa * (sigma_n < p.ten ? sigma_n : p.ten);
    // strict: a bond with zero strength holds until it is loaded at all
    if (u.sigma > p.ten) {
      u.state = kBrokeTension;
    } else if (u.tau > u.shear_strength) {
      u.state = kBrokeShear;
    }
    if (u.state != kBonded) {
      // the hot loop needs the energy only when a bond fails (the released energy)
      u.energy = energy(u.fn, u.fs, u.m, p, s);
      u.fn = u.fs = u.m = 0.0;
    }
    return u;
  }

  /// Entry point for tests and analysis: update() with the strain energy always filled in.
  static BondUpdate single(Real dn, Real ds, Real dtheta, Real fn, Real fs, Real m,
                           const BondParams& p, const BondSection& s) {
    BondUpdate u = update(dn, ds, dtheta, fn, fs, m, p, s);
    if (u.state == kBonded) u.energy = energy(u.fn, u.fs, u.m, p, s);
    return u;
  }

  /// ½F̄n²/(k̄nĀ) + ½F̄s²/(k̄sĀ) + ½M̄²/(k̄nĪ), J.
  static inline Real energy(Real fn, Real fs, Real m, const BondParams& p, const BondSection& s) {
    Real e = 0.0;
    if (p.kn > 0.0) e += 0.5 * fn * fn / (p.kn * s.area) + 0.5 * m * m / (p.kn * s.inertia);
    if (p.ks > 0.0) e += 0.5 * fs * fs / (p.ks * s.area);
    return e;
  }
};

}  // namespace gbm
