#include "gbm/integrate/fire.hpp"

#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"

namespace gbm {

namespace {
// 1 where the component is free, 0 where fixed (a fixed component keeps its velocity).
inline Real free_x(std::uint8_t fix) { return (fix & kFixVx) ? 0.0 : 1.0; }
inline Real free_y(std::uint8_t fix) { return (fix & kFixVy) ? 0.0 : 1.0; }
inline Real free_spin(std::uint8_t fix) { return (fix & kFixSpin) ? 0.0 : 1.0; }

/// Partial sums of one chunk: power (W), |v|² and |F|² of the translations, |ω|² and |M|² of
/// the rotations.
struct FireSums {
  Real power = 0.0, vv = 0.0, ff = 0.0, ww = 0.0, mm = 0.0;
};
constexpr std::size_t kFireSums = 5;
}  // namespace

void fire_update(ParticleState& P, Workspace& work, FireControl& fire, int threads) {
  const Index n = P.size();
  const Index nchunk = n_chunks(n);
  ChunkSums& sums = work.fire_sums;
  sums.assign(kFireSums * static_cast<std::size_t>(nchunk), 0.0);
  Real* v = P.vel.data();
  Real* w = P.spin.data();
  const Real* f = P.force.data();
  const Real* mo = P.moment.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
  for (Index ch = 0; ch < nchunk; ++ch) {
    FireSums s;
    const Index k1 = std::min(n, (ch + 1) * kChunk);
    for (Index k = ch * kChunk; k < k1; ++k) {
      const Real mx = free_x(P.fixity[k]), my = free_y(P.fixity[k]), ms = free_spin(P.fixity[k]);
      const Real vx = mx * v[2 * k], vy = my * v[2 * k + 1], wk = ms * w[k];
      const Real fx = mx * f[2 * k], fy = my * f[2 * k + 1], mk = ms * mo[k];
      s.power += fx * vx + fy * vy + mk * wk;
      s.vv += vx * vx + vy * vy;
      s.ff += fx * fx + fy * fy;
      s.ww += wk * wk;
      s.mm += mk * mk;
    }
    Real* out = &sums[kFireSums * static_cast<std::size_t>(ch)];
    out[0] = s.power, out[1] = s.vv, out[2] = s.ff, out[3] = s.ww, out[4] = s.mm;
  }
  FireSums t;  // added in chunk order: the same totals for any thread count
  for (std::size_t ch = 0; ch < static_cast<std::size_t>(nchunk); ++ch) {
    const Real* in = &sums[kFireSums * ch];
    t.power += in[0], t.vv += in[1], t.ff += in[2], t.ww += in[3], t.mm += in[4];
  }
  const bool go = t.power > 0.0;
  // translations turn towards F, rotations towards M, each on its own norms (units differ)
  const Real keep = go ? 1.0 - fire.alpha : 0.0;
  const Real turn_v = go && t.ff > 0.0 ? fire.alpha * std::sqrt(t.vv / t.ff) : 0.0;
  const Real turn_w = go && t.mm > 0.0 ? fire.alpha * std::sqrt(t.ww / t.mm) : 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
  for (Index k = 0; k < n; ++k) {
    if (free_x(P.fixity[k]) > 0.0) v[2 * k] = keep * v[2 * k] + turn_v * f[2 * k];
    if (free_y(P.fixity[k]) > 0.0) v[2 * k + 1] = keep * v[2 * k + 1] + turn_v * f[2 * k + 1];
    if (free_spin(P.fixity[k]) > 0.0) w[k] = keep * w[k] + turn_w * mo[k];
  }
  if (go) {
    if (++fire.n_positive > fire.n_min) {
      fire.alpha *= fire.f_alpha;
      fire.dt_factor = std::min(1.0, fire.dt_factor * fire.f_inc);
    }
  } else {
    fire.alpha = fire.alpha_start;
    fire.dt_factor = std::max(fire.dt_factor_min, fire.dt_factor * fire.f_dec);
    fire.n_positive = 0;
  }
}

}  // namespace gbm
