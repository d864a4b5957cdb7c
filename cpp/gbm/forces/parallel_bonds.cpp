// Family 2: parallel bonds (PFC `linearpbond`), the bond loop and its crack log.
#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"
#include "gbm/forces/crack_log.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"

namespace gbm {

FamilyTotals parallel_bond_forces(const Model& model, State& state, Workspace& work, Real dt,
                                  int threads) {
  const ParticleState& P = state.particles;
  BondTable& B = state.bonds;
  const bool track = model.track_energy;
  const Index nb = B.size();
  const Index nchunk = n_chunks(nb);
  work.bond_strain.assign(static_cast<std::size_t>(nchunk), 0.0);
  work.bond_lost.assign(static_cast<std::size_t>(nchunk), 0.0);
  Index failed = 0;
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1) reduction(+ : failed)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real e = 0.0, lost = 0.0;
    const Index b1 = std::min(nb, (ch + 1) * kChunk);
    for (Index b = ch * kChunk; b < b1; ++b) {
      if (B.state[b] != kBonded) continue;  // failed, waiting for compaction: no force
      const Index i = B.i[b], j = B.j[b];
      const PairFrame f = pair_frame(px, i, j);
      const Real gap = f.d - pr[i] - pr[j];
      const Real ai = pr[i] + 0.5 * gap, aj = pr[j] + 0.5 * gap;
      const Real dvx = pv[2 * j] - pv[2 * i], dvy = pv[2 * j + 1] - pv[2 * i + 1];
      const Real vn = dvx * f.nx + dvy * f.ny;
      const Real vt = -dvx * f.ny + dvy * f.nx - pw[j] * aj - pw[i] * ai;
      const BondUpdate u =
          ParallelBondEvaluator::update(vn * dt, vt * dt, (pw[j] - pw[i]) * dt, B.fn[b], B.fs[b],
                                        B.moment[b], B.params[b], B.section[b]);
      B.fn[b] = u.fn;
      B.fs[b] = u.fs;
      B.moment[b] = u.m;
      B.fx[b] = u.fn * f.nx - u.fs * f.ny;
      B.fy[b] = u.fn * f.ny + u.fs * f.nx;
      B.mi[b] = -ai * u.fs - u.m;
      B.mj[b] = -aj * u.fs + u.m;
      if (u.state != kBonded) {
        B.state[b] = u.state;
        B.fresh[b] = 1;
        B.released[b] = u.energy;
        lost += u.energy;
        ++failed;
      } else if (track) {
        e += ParallelBondEvaluator::energy(u.fn, u.fs, u.m, B.params[b], B.section[b]);
      }
    }
    work.bond_strain[ch] = e;
    work.bond_lost[ch] = lost;
  }
  FamilyTotals t;
  t.strain = sum_in_order(work.bond_strain, nchunk);
  t.released = sum_in_order(work.bond_lost, nchunk);
  t.failed = failed;
  return t;
}

void log_bond_cracks(State& state) {
  BondTable& B = state.bonds;
  const ParticleState& P = state.particles;
  log_fresh_links(B, state.cracks, [&](Index b) {
    const Index i = B.i[b], j = B.j[b];
    const CentreLine c = centre_line(P, i, j);
    const Real ai = P.radius[i] + 0.5 * (c.len - P.radius[i] - P.radius[j]);
    const CrackMode mode = B.state[b] == kBrokeTension ? kTension : kShear;
    // the crack runs across the bond
    return crack_event(P, state.clock, i, j, B.tag_a[b], B.tag_b[b], kParallelBond, mode,
                       P.pos(i, 0) + ai * c.n.x(), P.pos(i, 1) + ai * c.n.y(),
                       crack_angle(c.n.x(), c.n.y()), B.released[b]);
  });
}

}  // namespace gbm
