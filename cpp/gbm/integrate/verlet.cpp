#include "gbm/integrate/verlet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "gbm/core/errors.hpp"
#include "gbm/forces/chunks.hpp"

namespace gbm {

namespace {

inline Real damped(Real f, Real v, Real alpha) {
  // local damping: F·(1 − α·sign(F·v)), sign(0) = 0. Branch-free: while a specimen cracks the
  // sign of F·v is random and a branch mispredicts; the products are the same as the branches'
  // (1 − α·1 = 1 − α exactly). The sign is a difference of selects of doubles, so that the
  // vectorised kick has no integer lanes.
  const Real fv = f * v;
  const Real sign = (fv > 0.0 ? 1.0 : 0.0) - (fv < 0.0 ? 1.0 : 0.0);
  return f * (1.0 - alpha * sign);
}

/// Partial sums (J) of one chunk of the kick: centred kinetic energy, damping loss, work of
/// gravity, work of the prescribed velocities.
struct KickSums {
  Real ke = 0.0, damp = 0.0, grav = 0.0, fixw = 0.0;
};

/// Kick and drift one translational component a of particle k; `fixed`: it keeps its velocity.
inline void kick_component(Real* x, Real* v, Real f, Real g, Real m, Real inv_m, bool fixed,
                           Real alpha, Real kick, Real dt, bool track, KickSums& s) {
  const Real v0 = *v;
  if (fixed) {
    if (track) {
      s.fixw -= (f - g) * v0 * kick;
      s.ke += 0.5 * m * v0 * v0;
    }
  } else {
    const Real fd = damped(f, v0, alpha);
    const Real v1 = v0 + fd * inv_m * kick;
    *v = v1;
    if (track) {
      const Real vc = 0.5 * (v0 + v1);
      s.ke += 0.5 * m * vc * vc;
      s.damp += (f - fd) * vc * kick;
      s.grav += g * vc * kick;
    }
  }
  *x += *v * dt;
}

/// Kick and drift the rotation of particle k.
inline void kick_rotation(Real* th, Real* w, Real mo, Real inertia, bool fixed, Real alpha,
                          Real kick, Real dt, bool track, KickSums& s) {
  const Real w0 = *w;
  if (fixed) {
    if (track) {
      s.fixw -= mo * w0 * kick;
      s.ke += 0.5 * inertia * w0 * w0;
    }
  } else {
    const Real md = damped(mo, w0, alpha);
    const Real w1 = w0 + md / inertia * kick;
    *w = w1;
    if (track) {
      const Real wc = 0.5 * (w0 + w1);
      s.ke += 0.5 * inertia * wc * wc;
      s.damp += (mo - md) * wc * kick;
    }
  }
  *th += *w * dt;
}

/// Whether row k's position, rotation and velocities are all finite (their sum is: a sum that
/// overflows counts as not finite).
inline bool finite_row(const Real* x, const Real* v, const Real* w, const Real* th, Index k) {
  return std::isfinite(x[2 * k] + x[2 * k + 1] + v[2 * k] + v[2 * k + 1] + w[k] + th[k]);
}

/// The kick and drift of rows [k0, k1) without the energy sums, written with selects (no branch
/// on fixity or on the finite check) so that the compiler vectorises it: value for value the
/// operations of kick_component and kick_rotation. kAnyFixed false: no row of the range is fixed
/// (the fixity bytes are not read, and the loop has only double lanes). Returns the largest
/// squared displacement since the build (xb: the positions then, (N, 2) m) and false if a row's
/// finite_row sum is not finite (x − x is 0 for finite x, NaN for ±inf and NaN).
template <bool kAnyFixed>
bool kick_drift_untracked(ParticleState& P, const Real* xb, Index k0, Index k1, Real alpha,
                          Real kick, Real dt, Real& max_d2_out) {
  Real* x = P.pos.data();
  Real* v = P.vel.data();
  Real* w = P.spin.data();
  Real* th = P.rot.data();
  const Real *f = P.force.data(), *mo = P.moment.data();
  const Real *mass = P.mass.data(), *inertia = P.inertia.data();
  const std::uint8_t* fixity = P.fixity.data();
  Real max_d2 = 0.0, probe = 0.0;
#pragma omp simd reduction(max : max_d2) reduction(+ : probe)
  for (Index k = k0; k < k1; ++k) {
    const Real inv_m = 1.0 / mass[k];
    const unsigned fix = kAnyFixed ? fixity[k] : 0u;
    const Real vx0 = v[2 * k], vy0 = v[2 * k + 1], w0 = w[k];
    const Real vx1 = vx0 + damped(f[2 * k], vx0, alpha) * inv_m * kick;
    const Real vy1 = vy0 + damped(f[2 * k + 1], vy0, alpha) * inv_m * kick;
    const Real w1 = w0 + damped(mo[k], w0, alpha) / inertia[k] * kick;
    const Real vx = (fix & kFixVx) ? vx0 : vx1;
    const Real vy = (fix & kFixVy) ? vy0 : vy1;
    const Real ws = (fix & kFixSpin) ? w0 : w1;
    const Real px = x[2 * k] + vx * dt, py = x[2 * k + 1] + vy * dt, pth = th[k] + ws * dt;
    v[2 * k] = vx;
    v[2 * k + 1] = vy;
    w[k] = ws;
    x[2 * k] = px;
    x[2 * k + 1] = py;
    th[k] = pth;
    const Real ddx = px - xb[2 * k], ddy = py - xb[2 * k + 1];
    max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
    const Real all = px + py + vx + vy + ws + pth;  // finite_row's sum, in its order
    probe += all - all;
  }
  max_d2_out = std::max(max_d2_out, max_d2);
  return probe == 0.0;
}

/// One chunk [k0, k1) of the untracked kick: the vectorised pass (the variant that skips the
/// fixity bytes where no row of the chunk is fixed), then, only where it met a non-finite value,
/// the largest such row into `bad`.
void kick_chunk_untracked(ParticleState& P, const Real* xb, Index k0, Index k1, Real alpha,
                          Real kick, Real dt, Real& max_d2, Index& bad) {
  const std::uint8_t* fixity = P.fixity.data();
  std::uint8_t any_fixed = 0;  // an OR over the chunk's fixity bytes (vectorised, no early exit)
#pragma omp simd reduction(| : any_fixed)
  for (Index k = k0; k < k1; ++k) any_fixed |= fixity[k];
  const bool finite = any_fixed != 0
                          ? kick_drift_untracked<true>(P, xb, k0, k1, alpha, kick, dt, max_d2)
                          : kick_drift_untracked<false>(P, xb, k0, k1, alpha, kick, dt, max_d2);
  if (finite) return;
  for (Index k = k0; k < k1; ++k)
    if (!finite_row(P.pos.data(), P.vel.data(), P.spin.data(), P.rot.data(), k))
      bad = std::max(bad, k);
}

}  // namespace

void integrate(const Model& model, State& state, Workspace& work, Real dt, int threads) {
  ParticleState& P = state.particles;
  Clock& clock = state.clock;
  // velocities live at t − Δt_prev/2: with a changed Δt, the kick to t + Δt/2 spans the mean
  // of the two half-steps (second order for a variable step; a plain Δt kick heats the system)
  const Real kick = clock.dt_prev > 0.0 ? 0.5 * (clock.dt_prev + dt) : dt;
  clock.dt_prev = dt;
  const Index n = P.size();
  const Real alpha = model.damping;
  const bool track = model.track_energy;
  const Real gx = model.gravity.x(), gy = model.gravity.y();
  const Index nchunk = n_chunks(n);
  for (ChunkSums* sums : {&work.sum_a, &work.sum_b, &work.sum_c, &work.sum_d})
    sums->assign(static_cast<std::size_t>(nchunk), 0.0);
  Real* x = P.pos.data();
  Real* v = P.vel.data();
  Real* w = P.spin.data();
  Real* th = P.rot.data();
  const Real* f = P.force.data();
  const Real* mo = P.moment.data();
  const Real* xb = state.pos_at_build.data();
  Real max_d2 = 0.0;
  Index bad = -1;

#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1) \
    reduction(max                                                              \
              : max_d2, bad)
  for (Index ch = 0; ch < nchunk; ++ch) {
    KickSums s;
    const Index k1 = std::min(n, (ch + 1) * kChunk);
    if (!track) {  // the lab tests' and the genesis's case: no sums, a vectorised pass
      kick_chunk_untracked(P, xb, ch * kChunk, k1, alpha, kick, dt, max_d2, bad);
      continue;  // the chunk's sums stay 0
    }
    for (Index k = ch * kChunk; k < k1; ++k) {
      const Real m = P.mass[k], inv_m = 1.0 / m;
      const std::uint8_t fix = P.fixity[k];
      kick_component(&x[2 * k], &v[2 * k], f[2 * k], m * gx, m, inv_m, fix & kFixVx, alpha, kick,
                     dt, track, s);
      kick_component(&x[2 * k + 1], &v[2 * k + 1], f[2 * k + 1], m * gy, m, inv_m, fix & kFixVy,
                     alpha, kick, dt, track, s);
      kick_rotation(&th[k], &w[k], mo[k], P.inertia[k], fix & kFixSpin, alpha, kick, dt, track, s);
      const Real ddx = x[2 * k] - xb[2 * k], ddy = x[2 * k + 1] - xb[2 * k + 1];
      max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
      if (!finite_row(x, v, w, th, k)) bad = std::max(bad, k);
    }
    work.sum_a[ch] = s.ke;
    work.sum_b[ch] = s.damp;
    work.sum_c[ch] = s.grav;
    work.sum_d[ch] = s.fixw;
  }
  if (bad >= 0)
    throw SimulationError(concat("non-finite position or velocity of particle tag ", P.tag[bad],
                                 " (row ", bad, ") at step ", clock.step));
  clock.max_disp = std::sqrt(max_d2);

  if (track) {
    Energy& e = state.energy;
    e.kinetic = sum_in_order(work.sum_a, nchunk);
    e.strain = clock.strain_pending;
    e.strain_bond = clock.strain_bond_pending;
    e.strain_joint = clock.strain_joint_pending;
    e.dissipated_damping += sum_in_order(work.sum_b, nchunk);
    e.work_body += sum_in_order(work.sum_c, nchunk);
    e.work_boundary += sum_in_order(work.sum_d, nchunk);
    // walls move during this step's drift with the forces of time t
    for (const Wall& wl : state.walls) e.work_boundary -= wl.force.dot(wl.velocity) * dt;
  }
  for (Wall& wl : state.walls) {
    wl.point += wl.velocity * dt;
    wl.moved += wl.velocity * dt;
  }
}

void update_servos(std::vector<Wall>& walls, Real dt) {
  for (Wall& wl : walls) {
    if (!wl.servo) continue;
    const Real push = -wl.force.dot(wl.normal);
    const Real error = wl.servo_force - push;  // > 0: push harder, move towards the particles
    Real vn = wl.contact_stiffness > 0.0 ? wl.servo_gain * error / (wl.contact_stiffness * dt)
                                         : std::copysign(wl.servo_vmax, error);
    vn = std::clamp(vn, -wl.servo_vmax, wl.servo_vmax);
    const Vec2 tangential = wl.velocity - wl.velocity.dot(wl.normal) * wl.normal;
    wl.velocity = tangential + vn * wl.normal;
  }
}

}  // namespace gbm
