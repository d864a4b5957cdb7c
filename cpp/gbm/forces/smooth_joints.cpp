// Family 3: smooth joints on grain boundaries (PFC `smoothjoint`), the joint loop and its crack
// log.
#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"
#include "gbm/forces/crack_log.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"

namespace gbm {

FamilyTotals smooth_joint_forces(const Model& model, State& state, Workspace& work, Real dt,
                                 int threads) {
  JointTable& J = state.joints;
  const Index nj = J.size();
  FamilyTotals t;
  if (nj == 0) return t;  // a scene without joints pays nothing
  const ParticleState& P = state.particles;
  const bool track = model.track_energy;
  const Index nchunk = n_chunks(nj);
  work.joint_strain.assign(static_cast<std::size_t>(nchunk), 0.0);
  work.joint_slip.assign(static_cast<std::size_t>(nchunk), 0.0);
  work.joint_lost.assign(static_cast<std::size_t>(nchunk), 0.0);
  Index failed = 0;
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1) reduction(+ : failed)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real e = 0.0, dissipated = 0.0, lost = 0.0;
    const Index q1 = std::min(nj, (ch + 1) * kChunk);
    for (Index q = ch * kChunk; q < q1; ++q) {
      const Index i = J.i[q], j = J.j[q];
      const MidGapPoint g = mid_gap_point(px, pr, i, j);
      // velocity of each body's material point at x_c: v + ω ẑ × r
      const Real dux = (pv[2 * j] - pw[j] * g.rjy) - (pv[2 * i] - pw[i] * g.riy);
      const Real duy = (pv[2 * j + 1] + pw[j] * g.rjx) - (pv[2 * i + 1] + pw[i] * g.rix);
      const Real nx = J.nx[q], ny = J.ny[q];
      const Real sx = -ny, sy = nx;  // ŝ = ẑ × n̂_j
      const Real dun = -(dux * nx + duy * ny) * dt;
      const Real dus = (dux * sx + duy * sy) * dt;
      const JointUpdate u =
          SmoothJointEvaluator::update(dun, dus, J.vars[q], J.params[q], J.area[q]);
      J.vars[q] = u.v;
      J.slip[q] = u.slip ? 1 : 0;
      const Real fx = u.v.fn * nx + u.v.fs * sx, fy = u.v.fn * ny + u.v.fs * sy;  // on j
      J.fx[q] = fx;
      J.fy[q] = fy;
      J.mi[q] = -(g.rix * fy - g.riy * fx);
      J.mj[q] = g.rjx * fy - g.rjy * fx;
      if (u.failed) {
        J.fresh[q] = 1;
        J.released[q] = u.released;
        lost += u.released;
        ++failed;
      }
      if (track) {
        e += SmoothJointEvaluator::energy(u.v.fn, u.v.fs, J.params[q], J.area[q]);
        dissipated += u.dissipated;
      }
    }
    work.joint_strain[ch] = e;
    work.joint_slip[ch] = dissipated;
    work.joint_lost[ch] = lost;
  }
  t.strain = sum_in_order(work.joint_strain, nchunk);
  t.dissipated = sum_in_order(work.joint_slip, nchunk);
  t.released = sum_in_order(work.joint_lost, nchunk);
  t.failed = failed;
  return t;
}

void log_joint_cracks(State& state) {
  JointTable& J = state.joints;
  const ParticleState& P = state.particles;
  log_fresh_links(J, state.cracks, [&](Index q) {
    const Index i = J.i[q], j = J.j[q];
    const MidGapPoint g = mid_gap_point(P.pos.data(), P.radius.data(), i, j);
    const CrackMode mode = J.vars[q].state == kJointBrokeTension ? kTension : kShear;
    // the crack runs along the joint plane
    return crack_event(P, state.clock, i, j, J.tag_a[q], J.tag_b[q], kSmoothJoint, mode,
                       P.pos(i, 0) + g.rix, P.pos(i, 1) + g.riy, crack_angle(J.nx[q], J.ny[q]),
                       J.released[q]);
  });
}

}  // namespace gbm
