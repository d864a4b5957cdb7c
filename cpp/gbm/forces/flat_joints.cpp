// Family 4: flat joints (PFC `flatjoint`, 2D), the flat-joint loop and its crack log (one crack
// per element that breaks).
#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"
#include "gbm/forces/crack_log.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"

namespace gbm {

// The interface frame: n̂ along the centre line (it turns with the pair, as PFC's), t̂ = ẑ × n̂,
// the contact point mid-gap (pair_frame.hpp).

FamilyTotals flat_joint_forces(const Model& model, State& state, Workspace& work, Real dt,
                               int threads) {
  FlatJointTable& F = state.flat_joints;
  const Index nf = F.size();
  FamilyTotals t;
  if (nf == 0) return t;  // a scene without flat joints pays nothing
  const ParticleState& P = state.particles;
  const Index nchunk = n_chunks(nf);
  work.flat_strain.assign(static_cast<std::size_t>(nchunk), 0.0);
  work.flat_slip.assign(static_cast<std::size_t>(nchunk), 0.0);
  work.flat_lost.assign(static_cast<std::size_t>(nchunk), 0.0);
  Index failed = 0;
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();
  const Real thickness = model.thickness;
  const bool track = model.track_energy;
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1) reduction(+ : failed)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real e = 0.0, dissipated = 0.0, lost = 0.0;
    const Index q1 = std::min(nf, (ch + 1) * kChunk);
    for (Index q = ch * kChunk; q < q1; ++q) {
      const Index i = F.i[q], j = F.j[q];
      const MidGapPoint g = mid_gap_point(px, pr, i, j);
      // velocity of each body's material point at x_c: v + ω ẑ × r
      const Real dux = (pv[2 * j] - pw[j] * g.rjy) - (pv[2 * i] - pw[i] * g.riy);
      const Real duy = (pv[2 * j + 1] + pw[j] * g.rjx) - (pv[2 * i + 1] + pw[i] * g.rix);
      const Real tx = -g.f.ny, ty = g.f.nx;  // t̂ = ẑ × n̂
      const Real dus = (dux * tx + duy * ty) * dt;
      const FlatJointGeometry& geo = F.geometry[q];
      const Real gap = geo.gap0 + (g.f.d - geo.d0);
      const FlatJointUpdate u = FlatJointEvaluator::update(
          gap, dus, (pw[j] - pw[i]) * dt, F.vars[q], F.params[q], geo, thickness, track);
      F.fn[q] = u.fn;
      F.fs[q] = u.fs;
      F.moment[q] = u.moment;
      const Real fx = u.fn * g.f.nx + u.fs * tx, fy = u.fn * g.f.ny + u.fs * ty;  // on j
      F.fx[q] = fx;
      F.fy[q] = fy;
      F.mi[q] = -(g.rix * fy - g.riy * fx) - u.moment;
      F.mj[q] = g.rjx * fy - g.rjy * fx + u.moment;
      if (u.broke) {
        F.fresh[q] = u.broke;
        F.released[q] = u.released;
        lost += u.released;
        for (int b = 0; b < geo.n; ++b) failed += (u.broke >> b) & 1u;
      }
      e += u.strain;
      dissipated += u.dissipated;
    }
    work.flat_strain[ch] = e;
    work.flat_slip[ch] = dissipated;
    work.flat_lost[ch] = lost;
  }
  t.strain = sum_in_order(work.flat_strain, nchunk);
  t.dissipated = sum_in_order(work.flat_slip, nchunk);
  t.released = sum_in_order(work.flat_lost, nchunk);
  t.failed = failed;
  return t;
}

void log_flat_joint_cracks(State& state) {
  FlatJointTable& F = state.flat_joints;
  const ParticleState& P = state.particles;
  for (Index q = 0; q < F.size(); ++q) {
    const std::uint8_t broke = F.fresh[q];
    if (!broke) continue;
    F.fresh[q] = 0;
    const Index i = F.i[q], j = F.j[q];
    const MidGapPoint g = mid_gap_point(P.pos.data(), P.radius.data(), i, j);
    const FlatJointGeometry& geo = F.geometry[q];
    int n_broke = 0;
    for (int b = 0; b < geo.n; ++b) n_broke += (broke >> b) & 1;
    for (int b = 0; b < geo.n; ++b) {
      if (!((broke >> b) & 1)) continue;
      // each element is one crack at its centroid, along the interface; the energy the joint
      // released this step is shared equally by the elements that broke
      const Real rho = geo.radius * (geo.n - 2 * b - 1) / geo.n;
      const CrackMode mode = F.vars[q].state[b] == kFlatBrokeTension ? kTension : kShear;
      state.cracks.push_back(crack_event(P, state.clock, i, j, F.tag_a[q], F.tag_b[q], kFlatJoint,
                                         mode, P.pos(i, 0) + g.rix - rho * g.f.ny,
                                         P.pos(i, 1) + g.riy + rho * g.f.nx,
                                         crack_angle(g.f.nx, g.f.ny), F.released[q] / n_broke));
    }
    F.released[q] = 0.0;
  }
}

}  // namespace gbm
