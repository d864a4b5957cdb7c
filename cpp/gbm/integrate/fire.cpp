#include "gbm/integrate/fire.hpp"

#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"

namespace gbm {

namespace {
// 1 where the component is free, 0 where fixed (a fixed component keeps its velocity).
inline Real free_x(std::uint8_t fix) { return (fix & kFixVx) ? 0.0 : 1.0; }
inline Real free_y(std::uint8_t fix) { return (fix & kFixVy) ? 0.0 : 1.0; }
}  // namespace

void fire_update(ParticleState& P, Workspace& work, FireControl& fire, int threads) {
  const Index n = P.size();
  const Index nchunk = n_chunks(n);
  for (ChunkSums* sums : {&work.sum_a, &work.sum_b, &work.sum_c})
    sums->assign(static_cast<std::size_t>(nchunk), 0.0);
  Real* v = P.vel.data();
  const Real* f = P.force.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real power = 0.0, vv = 0.0, ff = 0.0;
    const Index k1 = std::min(n, (ch + 1) * kChunk);
    for (Index k = ch * kChunk; k < k1; ++k) {
      const Real mx = free_x(P.fixity[k]), my = free_y(P.fixity[k]);
      const Real vx = mx * v[2 * k], vy = my * v[2 * k + 1];
      const Real fx = mx * f[2 * k], fy = my * f[2 * k + 1];
      power += fx * vx + fy * vy;
      vv += vx * vx + vy * vy;
      ff += fx * fx + fy * fy;
    }
    work.sum_a[ch] = power;
    work.sum_b[ch] = vv;
    work.sum_c[ch] = ff;
  }
  const Real power = sum_in_order(work.sum_a, nchunk);
  const Real v_norm = std::sqrt(sum_in_order(work.sum_b, nchunk));
  const Real f_norm = std::sqrt(sum_in_order(work.sum_c, nchunk));
  if (power > 0.0) {
    const Real keep = 1.0 - fire.alpha;
    const Real turn = f_norm > 0.0 ? fire.alpha * v_norm / f_norm : 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
    for (Index k = 0; k < n; ++k) {
      if (free_x(P.fixity[k]) > 0.0) v[2 * k] = keep * v[2 * k] + turn * f[2 * k];
      if (free_y(P.fixity[k]) > 0.0) v[2 * k + 1] = keep * v[2 * k + 1] + turn * f[2 * k + 1];
    }
    if (++fire.n_positive > fire.n_min) {
      fire.alpha *= fire.f_alpha;
      fire.dt_factor = std::min(1.0, fire.dt_factor * fire.f_inc);
    }
  } else {
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
    for (Index k = 0; k < n; ++k) {
      if (free_x(P.fixity[k]) > 0.0) v[2 * k] = 0.0;
      if (free_y(P.fixity[k]) > 0.0) v[2 * k + 1] = 0.0;
      if (!(P.fixity[k] & kFixSpin)) P.spin[k] = 0.0;
    }
    fire.alpha = fire.alpha_start;
    fire.dt_factor *= fire.f_dec;
    fire.n_positive = 0;
  }
}

}  // namespace gbm
