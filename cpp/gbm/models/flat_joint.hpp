// PFC `flatjoint` (2D; Potyondy 2012, Itasca's flat-joint model): an interface of N elements
// between two discs, each bonded (tension, cohesion, friction angle) or unbonded (friction),
// breaking one by one. Force and moment come from the element stresses, integrated exactly over
// each element's linear gap; there is no bending spring and no linear spring in parallel.
// docs/theory.md, "Flat joint", derives every formula used here.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "gbm/core/types.hpp"

namespace gbm {

/// Most elements one 2D flat joint may have (PFC's fj_nr; 2 is its default).
constexpr int kMaxFlatElements = 8;

/// Parameters of one flat joint, shared by its elements (PFC names in brackets). Stiffnesses
/// are per unit area.
struct FlatJointParams {
  Real kn = 0.0;      ///< Pa/m [fj_kn]
  Real ks = 0.0;      ///< Pa/m [fj_ks]
  Real ten = 0.0;     ///< Pa, tensile strength σc [fj_ten]
  Real coh = 0.0;     ///< Pa, cohesion c [fj_coh]
  Real tan_fa = 0.0;  ///< –, tan φ of the bond friction angle [fj_fa]
  Real fric = 0.0;    ///< –, friction coefficient μ of unbonded elements [fj_fric]
};

/// f(name, p.field...) for each flat-joint parameter (checkpoint columns, in PFC's names).
template <class F, class... P>
void visit_flat_joint_params(F&& f, P&... p) {
  f("fj_kn", p.kn...);
  f("fj_ks", p.ks...);
  f("fj_ten", p.ten...);
  f("fj_coh", p.coh...);
  f("tan_fj_fa", p.tan_fa...);
  f("fj_fric", p.fric...);
}

/// PFC fj_state codes of one element: 0 never bonded, 1 bond broke in tension, 2 in shear,
/// 3 bonded. States 0–2 behave alike (unbonded: compression only, Coulomb friction).
enum FlatElementState : std::uint8_t {
  kFlatUnbonded = 0,
  kFlatBrokeTension = 1,
  kFlatBrokeShear = 2,
  kFlatBonded = 3
};

/// Fixed geometry of one flat joint, set at installation (PFC freezes it in the first cycle).
struct FlatJointGeometry {
  std::int32_t n = 1;  ///< elements N [fj_nr]
  Real radius = 0.0;   ///< m, half-length R̄ = λ min(R1, R2) of the interface [fj_radius]
  Real gap0 = 0.0;     ///< m, installation gap g0 ≥ 0 [fj_gap0]
  Real d0 = 0.0;       ///< m, centre distance at installation
};

template <class F, class... G>
void visit_flat_joint_geometry(F&& f, G&... g) {
  f("n_elements", g.n...);
  f("radius", g.radius...);
  f("gap0", g.gap0...);
  f("d0", g.d0...);
}

/// State of one flat joint between steps. Element e (0-based) has its centroid at
/// ρ_e = R̄(N − 2e − 1)/N along t̂ = ẑ × n̂ from the contact point (element 0 at the +t̂ end).
struct FlatJointVars {
  Real gap = 0.0;       ///< m, centre gap g_s at the last update (open +); g0 when installed
  Real rotation = 0.0;  ///< rad, relative rotation θ = ∫(ω_b − ω_a) dt since installation
  std::array<Real, kMaxFlatElements> fs{};  ///< N, element shear forces along t̂, on disc b
  std::array<Real, kMaxFlatElements> fn{};  ///< N, element normal forces, compression +
  std::array<std::uint8_t, kMaxFlatElements> state{};  ///< FlatElementState per element
};

/// Checkpoint column names of the per-element members (one dataset per element slot).
inline constexpr std::array<const char*, kMaxFlatElements> kFlatFsNames = {
    "fs0", "fs1", "fs2", "fs3", "fs4", "fs5", "fs6", "fs7"};
inline constexpr std::array<const char*, kMaxFlatElements> kFlatFnNames = {
    "fn0", "fn1", "fn2", "fn3", "fn4", "fn5", "fn6", "fn7"};
inline constexpr std::array<const char*, kMaxFlatElements> kFlatStateNames = {
    "state0", "state1", "state2", "state3", "state4", "state5", "state6", "state7"};

template <class F, class... V>
void visit_flat_joint_vars(F&& f, V&... v) {
  f("gap", v.gap...);
  f("rotation", v.rotation...);
  for (int e = 0; e < kMaxFlatElements; ++e) f(kFlatFsNames[e], v.fs[e]...);
  for (int e = 0; e < kMaxFlatElements; ++e) f(kFlatFnNames[e], v.fn[e]...);
  for (int e = 0; e < kMaxFlatElements; ++e) f(kFlatStateNames[e], v.state[e]...);
}

/// What one update of a flat joint returns besides its new state.
struct FlatJointUpdate {
  Real fn = 0.0;           ///< N, resultant normal force on b, compression +
  Real fs = 0.0;           ///< N, resultant shear force on b along t̂
  Real moment = 0.0;       ///< N·m, resultant moment M̃ on b about the contact point
  Real strain = 0.0;       ///< J, strain energy after the update (PFC eq. 25; 0 untracked)
  Real dissipated = 0.0;   ///< J, slip energy of the update
  Real released = 0.0;     ///< J, strain energy lost by the elements that broke
  std::uint8_t broke = 0;  ///< bit e set: element e's bond broke in this update
  bool slip = false;       ///< some element slid
};

struct FlatJointEvaluator {
  /// One step of the joint: gap g_s = g0 + d − d0 at the centre (m, open +: from the distance,
  /// so it does not drift as an integrated gap would), shear increment
  /// dus (m, motion of b relative to a along t̂ at the contact point), rotation increment
  /// dtheta (rad), thickness t (m). `v` is updated in place. `track`: compute u.strain (the
  /// lab tests leave energy tracking off, and the step then skips it).
  static inline FlatJointUpdate update(Real gap, Real dus, Real dtheta, FlatJointVars& v,
                                       const FlatJointParams& p, const FlatJointGeometry& geo,
                                       Real thickness, bool track = true) {
    FlatJointUpdate u;
    const int n = geo.n;
    const Real half = geo.radius / n;                                 // r̄, element half-length
    const Real area = 2.0 * half * thickness;                         // A_e
    const Real inertia = 2.0 / 3.0 * thickness * half * half * half;  // I_e about its centroid
    const Real theta_old = v.rotation, gap_old = v.gap;
    v.rotation += dtheta;
    v.gap = gap;
    const Real theta = v.rotation;
    for (int e = 0; e < n; ++e) {
      const Real rho = geo.radius * (n - 2 * e - 1) / n;
      const Real g = gap - rho * theta;  // centroid gap, open +
      bool bonded = v.state[e] == kFlatBonded;
      Real ft, mb;  // tension-positive normal force and moment of the element's stress
      integrate(g, theta, half, bonded, p.kn * thickness, ft, mb);
      const Real sigma = ft / area;  // tension +
      const Real fs_old = v.fs[e];
      Real fs_trial = fs_old - p.ks * area * dus;
      if (bonded && sigma > p.ten) {
        // tension break: the element carries only what an unbonded one would
        const Real before = energy(ft, fs_trial, mb, p, area, inertia);
        v.state[e] = kFlatBrokeTension;
        bonded = false;
        integrate(g, theta, half, false, p.kn * thickness, ft, mb);
        v.fs[e] = 0.0;
        u.broke |= static_cast<std::uint8_t>(1u << e);
        u.released += before - energy(ft, 0.0, mb, p, area, inertia);
      } else if (bonded) {
        const Real limit = (p.coh - sigma * p.tan_fa) * area;  // τc·A, N
        if (std::abs(fs_trial) > limit) {
          const Real before = energy(ft, fs_trial, mb, p, area, inertia);
          v.state[e] = kFlatBrokeShear;
          bonded = false;
          integrate(g, theta, half, false, p.kn * thickness, ft, mb);
          v.fs[e] = 0.0;  // PFC 6/7: the shear force drops to zero, then rebuilds under friction
          u.broke |= static_cast<std::uint8_t>(1u << e);
          u.released += before - energy(ft, 0.0, mb, p, area, inertia);
        } else {
          v.fs[e] = fs_trial;
        }
      } else if (!(ft < 0.0)) {
        v.fs[e] = 0.0;  // open: no shear
      } else {
        // an element that closed during this step takes only the part of the increment after
        // its centroid touched (PFC eq. 22)
        const Real g_prev = gap_old - rho * theta_old;
        const Real alpha = (g_prev > 0.0 && g < 0.0) ? g / (g - g_prev) : 1.0;
        fs_trial = fs_old - p.ks * area * alpha * dus;
        const Real limit = -p.fric * ft;  // μ times the compression
        if (std::abs(fs_trial) > limit) {
          u.slip = true;
          const Real ksa = p.ks * area;
          if (ksa > 0.0) u.dissipated += limit * (std::abs(fs_trial) - limit) / ksa;
          fs_trial = std::copysign(limit, fs_trial);
        }
        v.fs[e] = fs_trial;
      }
      v.fn[e] = -ft;
      u.fn -= ft;
      u.fs += v.fs[e];
      u.moment += rho * ft + mb;
      if (track) u.strain += energy(ft, v.fs[e], mb, p, area, inertia);
    }
    return u;
  }

  /// Normal force (tension +) and moment about the element centroid of the stress k_n·g(s) over
  /// s ∈ [−r̄, r̄] with g(s) = g_c − sθ: everywhere if bonded, where g < 0 if not. `knt` = k_n·t.
  static inline void integrate(Real gc, Real theta, Real half, bool bonded, Real knt, Real& ft,
                               Real& mb) {
    Real s0 = -half, s1 = half;
    if (!bonded) {
      if (theta == 0.0) {
        if (!(gc < 0.0)) s1 = s0;
      } else {
        const Real root = gc / theta;  // g(root) = 0
        if (theta > 0.0)
          s0 = std::max(s0, std::min(root, half));  // closed for s > root
        else
          s1 = std::min(s1, std::max(root, -half));  // closed for s < root
      }
    }
    if (!(s1 > s0)) {
      ft = mb = 0.0;
      return;
    }
    // ∫ g ds and ∫ s g ds over [s0, s1], exact for the linear g
    ft = knt * (gc * (s1 - s0) - 0.5 * theta * (s1 * s1 - s0 * s0));
    mb = knt * (0.5 * gc * (s1 * s1 - s0 * s0) - theta * (s1 * s1 * s1 - s0 * s0 * s0) / 3.0);
  }

  /// ½F_n²/(k_n A) + ½F_s²/(k_s A) + ½M²/(k_n I), J (PFC eq. 25).
  static inline Real energy(Real fn, Real fs, Real m, const FlatJointParams& p, Real area,
                            Real inertia) {
    return spring(fn, p.kn * area) + spring(fs, p.ks * area) + spring(m, p.kn * inertia);
  }

 private:
  static inline Real spring(Real f, Real k) { return k > 0.0 ? 0.5 * f * f / k : 0.0; }
};

}  // namespace gbm
