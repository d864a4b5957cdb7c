// Disc–wall linear contacts: few, so serial and in table order.
#include <cmath>

#include "gbm/forces/forces.hpp"
#include "gbm/models/linear.hpp"

namespace gbm {

FamilyTotals wall_forces(const Model& model, State& state, Real dt) {
  ParticleState& P = state.particles;
  WallContactTable& W = state.wall_contacts;
  std::vector<Wall>& walls = state.walls;
  const bool track = model.track_energy;
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();
  Real* pf = P.force.data();
  Real* pm = P.moment.data();
  FamilyTotals t;
  for (Wall& w : walls) {
    w.force.setZero();
    w.contact_stiffness = 0.0;
    w.n_active = 0;
  }
  for (Index c = 0; c < W.size(); ++c) {
    const Index k = W.particle[c];
    Wall& wl = walls[W.wall[c]];
    const Real d =
        (px[2 * k] - wl.point.x()) * wl.normal.x() + (px[2 * k + 1] - wl.point.y()) * wl.normal.y();
    const Real overlap = pr[k] - d;
    if (!(overlap > 0.0)) {
      if (track && W.fs[c] != 0.0 && W.ks[c] > 0.0)
        t.dissipated += 0.5 * W.fs[c] * W.fs[c] / W.ks[c];
      W.fn[c] = W.fs[c] = W.fx[c] = W.fy[c] = W.moment[c] = 0.0;
      continue;
    }
    const Real nx = -wl.normal.x(), ny = -wl.normal.y();  // particle → wall
    const Real a = pr[k] - 0.5 * overlap;
    const Real vt =
        (wl.velocity.x() - pv[2 * k]) * (-ny) + (wl.velocity.y() - pv[2 * k + 1]) * nx - pw[k] * a;
    const LinearUpdate u =
        LinearEvaluator::update(overlap, vt * dt, W.fs[c], W.kn[c], W.ks[c], W.mu[c]);
    W.fn[c] = u.fn;
    W.fs[c] = u.fs;
    const Real wx = u.fn * nx - u.fs * ny, wy = u.fn * ny + u.fs * nx;  // on the wall
    W.fx[c] = -wx;
    W.fy[c] = -wy;
    W.moment[c] = -a * u.fs;
    pf[2 * k] += W.fx[c];
    pf[2 * k + 1] += W.fy[c];
    pm[k] += W.moment[c];
    wl.force += Vec2(wx, wy);
    wl.contact_stiffness += W.kn[c];
    ++wl.n_active;
    if (track) {
      t.strain += LinearEvaluator::energy(u.fn, u.fs, W.kn[c], W.ks[c]);
      t.dissipated += u.dissipated;
    }
  }
  return t;
}

}  // namespace gbm
