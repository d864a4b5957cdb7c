// Family 1: linear frictional contacts between discs (PFC `linear`), the contact loop.
#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"
#include "gbm/models/linear.hpp"

namespace gbm {

FamilyTotals linear_contact_forces(const Model& model, State& state, Workspace& work, Real dt,
                                   int threads) {
  const ParticleState& P = state.particles;
  ContactTable& C = state.contacts;
  const Index nc = C.size();
  const bool track = model.track_energy;
  const Index nchunk = n_chunks(nc);
  work.sum_a.assign(static_cast<std::size_t>(nchunk), 0.0);  // strain energy
  work.sum_b.assign(static_cast<std::size_t>(nchunk), 0.0);  // friction dissipation
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();

#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real strain = 0.0, friction = 0.0;
    const Index c1 = std::min(nc, (ch + 1) * kChunk);
    for (Index c = ch * kChunk; c < c1; ++c) {
      const Index a = C.i[c], b = C.j[c];
      const Real dx = px[2 * b] - px[2 * a], dy = px[2 * b + 1] - px[2 * a + 1];
      const Real sum_r = pr[a] + pr[b];
      const Real d2 = dx * dx + dy * dy;
      if (!(d2 < sum_r * sum_r)) {
        if (track && C.fs[c] != 0.0) friction += 0.5 * C.fs[c] * C.fs[c] / C.ks[c];
        C.fn[c] = C.fs[c] = C.fx[c] = C.fy[c] = C.mi[c] = C.mj[c] = 0.0;
        continue;
      }
      const PairFrame f = pair_frame(dx, dy, std::sqrt(d2));
      const Real overlap = sum_r - f.d;
      const Real ai = pr[a] - 0.5 * overlap, aj = pr[b] - 0.5 * overlap;
      // relative velocity of j w.r.t. i at the contact point, along t̂ = (−ny, nx)
      const Real vt = (pv[2 * b] - pv[2 * a]) * (-f.ny) + (pv[2 * b + 1] - pv[2 * a + 1]) * f.nx -
                      pw[b] * aj - pw[a] * ai;
      const LinearUpdate u =
          LinearEvaluator::update(overlap, vt * dt, C.fs[c], C.kn[c], C.ks[c], C.mu[c]);
      C.fn[c] = u.fn;
      C.fs[c] = u.fs;
      C.fx[c] = u.fn * f.nx - u.fs * f.ny;
      C.fy[c] = u.fn * f.ny + u.fs * f.nx;
      C.mi[c] = -ai * u.fs;
      C.mj[c] = -aj * u.fs;
      if (track) {
        strain += LinearEvaluator::energy(u.fn, u.fs, C.kn[c], C.ks[c]);
        friction += u.dissipated;
      }
    }
    work.sum_a[ch] = strain;
    work.sum_b[ch] = friction;
  }
  FamilyTotals t;
  t.strain = sum_in_order(work.sum_a, nchunk);
  t.dissipated = sum_in_order(work.sum_b, nchunk);
  return t;
}

}  // namespace gbm
