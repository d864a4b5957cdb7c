// Dynamics: collision time, energy conservation, momentum, a disc resting on a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fixtures.hpp"

using namespace gbm;

namespace {
constexpr Real kPi = 3.14159265358979323846;

// Least-squares slope of y against x.
Real slope(const std::vector<Real>& x, const std::vector<Real>& y) {
  const std::size_t n = x.size();
  Real mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k] / n, my += y[k] / n;
  Real sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k)
    sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
  return sxy / sxx;
}

struct DriftResult {
  Real mean = 0, fluct = 0, slope_per_step = 0;
  Real vibration = 0;  // 2 × mean kinetic energy: the energy of the vibration alone
};

// Undamped, frictionless packing in a box, compressed so that it vibrates about equilibrium.
DriftResult energy_drift(Real dt_fraction, int steps, int sample) {
  Simulation sim;
  // ω ≈ √(kn/m) ≈ 11 rad/s: 0.002 m/s moves a disc ~0.2 mm, far less than the ~0.05 m overlaps (and
  // keeps geometric nonlinearity, which lets the band wander, below 1e-4), so contacts neither open
  // nor close
  test::relaxed_box_packing(sim, test::linear(1e6, 0.0, 0.0), 0.002, 9);
  sim.set_timestep(dt_fraction * sim.stability_limit());
  sim.run(1);
  std::vector<Real> t, e;
  Real r_kin = 0.0;
  for (int s = 0; s < steps; s += sample) {
    sim.run(sample);
    t.push_back(sim.step());
    e.push_back(test::mechanical(sim));
    r_kin += sim.energy().kinetic;
  }
  DriftResult r;
  for (Real v : e) r.mean += v / e.size();
  for (Real v : e) r.fluct += (v - r.mean) * (v - r.mean) / e.size();
  r.fluct = std::sqrt(r.fluct);
  r.slope_per_step = slope(t, e);
  r.vibration = 2.0 * r_kin / e.size();
  return r;
}
}  // namespace

TEST(Dynamics, HeadOnCollisionDuration) {
  Simulation sim;
  const Real kn = 1e6, R = 1e-3, rho = 2500.0, v0 = 0.1;
  sim.set_linear(test::linear(kn, 0.0, 0.0));
  sim.set_damping(0.0);
  Vec2Array p(2, 2);
  p << 0.0, 0.0, 2.0 * R + 1e-5, 0.0;
  sim.add_discs(p, RealArray::Constant(2, R), RealArray::Constant(2, rho));
  sim.state.particles.vel(0, 0) = v0;
  sim.state.particles.vel(1, 0) = -v0;
  const Real m = sim.state.particles.mass[0];
  const Real expected = kPi * std::sqrt(0.5 * m / kn);  // m_eff = m/2
  sim.set_timestep(expected / 400.0);
  int in_contact = 0;
  Real vmax_before = 0.0;
  for (int s = 0; s < 2000; ++s) {
    sim.run(1);
    if (sim.contacts().size() > 0 && sim.contacts().fn[0] > 0.0) ++in_contact;
    vmax_before = std::max(vmax_before, std::abs(sim.state.particles.vel(0, 0)));
  }
  const Real duration = in_contact * expected / 400.0;
  EXPECT_NEAR(duration / expected, 1.0, 0.01);
  // elastic: the discs separate with the approach speed reversed
  EXPECT_NEAR(sim.state.particles.vel(0, 0), -v0, 1e-3 * v0);
  EXPECT_NEAR(sim.state.particles.vel(1, 0), v0, 1e-3 * v0);
}

TEST(Dynamics, UndampedPackingHasNoSecularEnergyDrift) {
  const auto a = energy_drift(0.25, 100000, 1);
  // drift: fitted slope per step below 1e-6 of the energy; and, stricter, the drift over the
  // whole run below 1 % of the vibration energy alone (the static prestress dominates the total)
  EXPECT_LT(std::abs(a.slope_per_step), 1e-6 * a.mean);
  EXPECT_LT(std::abs(a.slope_per_step) * 1e5, 1e-2 * a.vibration);
  // fluctuation inside Verlet's O((ω·Δt)²) band: (ω_max·Δt)² ≤ 0.25 at a quarter of the limit
  EXPECT_LT(a.fluct, 0.25 * a.vibration);
  // the band scales as Δt²: fit the order over Δt, Δt/2, Δt/4 (same physical time each)
  // short runs: the nonlinearity has not yet decorrelated the trajectories, so the same modes
  // are sampled at each Δt
  const auto a5 = energy_drift(0.25, 5000, 1);
  const auto b = energy_drift(0.125, 10000, 2);
  const auto c = energy_drift(0.0625, 20000, 4);
  std::printf("energy %g, vibration %g, fluctuation %g / %g / %g, slope %g per step\n", a.mean,
              a.vibration, a5.fluct, b.fluct, c.fluct, a.slope_per_step);
  const Real order = std::log(a5.fluct / c.fluct) / std::log(4.0);
  EXPECT_GT(order, 1.7);
  EXPECT_LT(order, 2.3);
  const Real ratio = a5.fluct / b.fluct;  // one halving alone: "about 4x", noisier
  EXPECT_GT(ratio, 2.5);
  EXPECT_LT(ratio, 6.0);
}

TEST(Dynamics, MomentumIsConservedToRoundOff) {
  Simulation sim;
  sim.set_linear(test::linear(1e5, 4e4, 0.4));
  sim.set_damping(0.0);  // local damping is an external force; the contacts alone conserve
  test::grid_packing(sim, 15, 15, 1.9, 0.9, 1.1, 0.1, 33);
  std::mt19937_64 rng(1);
  std::normal_distribution<Real> nv(0.0, 0.3);
  for (Index k = 0; k < sim.state.particles.size(); ++k) {
    sim.state.particles.vel.row(k) = Vec2(nv(rng), nv(rng)).transpose();
    sim.state.particles.spin[k] = nv(rng);
  }
  auto momentum = [&](Real& px, Real& py, Real& L, Real& scale) {
    px = py = L = scale = 0.0;
    const auto& P = sim.particles();
    for (Index k = 0; k < P.size(); ++k) {
      px += P.mass[k] * P.vel(k, 0);
      py += P.mass[k] * P.vel(k, 1);
      // angular momentum about the origin with the half-step velocities and positions at
      // t − Δt/2 (x − v·Δt/2), which the leapfrog conserves exactly for central + tangential pairs
      const Real xh = P.pos(k, 0) - 0.5 * sim.timestep() * P.vel(k, 0);
      const Real yh = P.pos(k, 1) - 0.5 * sim.timestep() * P.vel(k, 1);
      L += P.mass[k] * (xh * P.vel(k, 1) - yh * P.vel(k, 0)) + P.inertia[k] * P.spin[k];
      scale += P.mass[k] * P.vel.row(k).norm();
    }
  };
  sim.set_timestep(0.5 * sim.stability_limit());
  Real px0, py0, L0, s0, px1, py1, L1, s1;
  momentum(px0, py0, L0, s0);
  sim.run(5000);
  momentum(px1, py1, L1, s1);
  EXPECT_NEAR(px1, px0, 1e-12 * s0);
  EXPECT_NEAR(py1, py0, 1e-12 * s0);
  EXPECT_NEAR(L1, L0, 1e-10 * std::abs(L0));  // observed 1.5e-12 after 5,000 steps
  EXPECT_GT(sim.energy().dissipated_friction, 0.0) << "the test should involve sliding";
}

TEST(Dynamics, DiscRestingOnAWallCarriesItsWeight) {
  Simulation sim;
  const Real kn = 1e7, R = 2e-3, g = 9.81;
  sim.set_linear(test::linear(kn, 0.4 * kn, 0.5));
  sim.set_gravity(Vec2(0.0, -g));
  Vec2Array p(1, 2);
  p << 0.0, R + 1e-4;
  sim.add_discs(p, RealArray::Constant(1, R), RealArray::Constant(1, 2650.0));
  sim.add_wall(Vec2(0.0, 0.0), Vec2(0.0, 1.0), Vec2::Zero(), 0.5);
  sim.run(200000);
  const Real m = sim.state.particles.mass[0];
  EXPECT_NEAR(sim.state.walls[0].force.y(), -m * g, 1e-6 * m * g);
  EXPECT_NEAR(sim.state.walls[0].force.x(), 0.0, 1e-9 * m * g);
  EXPECT_NEAR(R - sim.state.particles.pos(0, 1), m * g / kn, 1e-6 * m * g / kn);  // static overlap
  EXPECT_NEAR(sim.state.particles.vel(0, 1), 0.0, 1e-9);
}
