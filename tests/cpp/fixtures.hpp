// Small scenes shared by the C++ tests.
#pragma once

#include <random>

#include "gbm/simulation.hpp"

namespace gbm::test {

/// nx × ny discs on a square grid of pitch `pitch`, radii uniform in [rmin, rmax], positions
/// jittered by ±jitter. Linear model kn/ks/mu given; no walls.
inline void grid_packing(Simulation& sim, int nx, int ny, Real pitch, Real rmin, Real rmax,
                         Real jitter, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> ur(rmin, rmax), uj(-jitter, jitter);
  const Index n = nx * ny;
  Vec2Array pos(n, 2);
  RealArray rad(n), rho(n);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const Index k = y * nx + x;
      pos(k, 0) = x * pitch + uj(rng);
      pos(k, 1) = y * pitch + uj(rng);
      rad[k] = ur(rng);
      rho[k] = 2600.0;
    }
  sim.add_discs(pos, rad, rho);
}

/// Four walls enclosing [x0, x1] × [y0, y1], normals pointing inwards.
inline void box_walls(Simulation& sim, Real x0, Real x1, Real y0, Real y1) {
  sim.add_wall(Vec2(x0, 0.0), Vec2(1.0, 0.0), Vec2::Zero(), 0.0);
  sim.add_wall(Vec2(x1, 0.0), Vec2(-1.0, 0.0), Vec2::Zero(), 0.0);
  sim.add_wall(Vec2(0.0, y0), Vec2(0.0, 1.0), Vec2::Zero(), 0.0);
  sim.add_wall(Vec2(0.0, y1), Vec2(0.0, -1.0), Vec2::Zero(), 0.0);
}

inline LinearParams linear(Real kn, Real ks, Real mu) {
  LinearParams p;
  p.kn = kn;
  p.ks = ks;
  p.fric = mu;
  return p;
}

/// 144 discs (R ≈ 1 m) compressed in a 22.9 m box and relaxed with damping to equilibrium; then
/// undamped, with small random velocities of scale v (m/s). Skin 0.5 m, so a vibration of a few
/// mm keeps the candidate set and the stability limit fixed.
inline void relaxed_box_packing(Simulation& sim, const LinearParams& lin, Real v, unsigned seed) {
  sim.set_linear(lin);
  grid_packing(sim, 12, 12, 1.9, 0.95, 1.05, 0.02, 21);
  box_walls(sim, -1.0, 11 * 1.9 + 1.0, -1.0, 11 * 1.9 + 1.0);
  sim.set_skin(0.5);
  sim.run(3000);
  // rattlers (fewer than 3 loaded contacts) would fly around undamped: remove them, relax again
  std::vector<int> loaded(sim.state.particles.size(), 0);
  const auto& C = sim.contacts();
  for (Index c = 0; c < C.size(); ++c)
    if (C.fn[c] > 0.0) ++loaded[C.i[c]], ++loaded[C.j[c]];
  for (const auto& wc : sim.wall_contacts().particle) ++loaded[wc];  // candidates, a bound
  std::vector<std::uint8_t> drop(sim.state.particles.size());
  for (Index k = 0; k < sim.state.particles.size(); ++k) drop[k] = loaded[k] < 3;
  sim.state.particles.remove(drop);
  sim.invalidate_lists();
  sim.run(3000);
  sim.set_damping(0.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<Real> nv(0.0, 1.0);
  for (Index k = 0; k < sim.state.particles.size(); ++k) {
    sim.state.particles.vel.row(k) = Vec2(nv(rng), nv(rng)).transpose() * v;
    sim.state.particles.spin[k] = 0.0;
  }
  sim.invalidate_forces();
  sim.refresh();
}

/// Total mechanical energy at the last velocity update.
inline Real mechanical(const Simulation& s) { return s.energy().kinetic + s.energy().strain; }

}  // namespace gbm::test
