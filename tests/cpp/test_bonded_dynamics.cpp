// Undamped bonded lattice vibrating without failure: no secular energy drift.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"

using namespace gbm;

TEST(BondedDynamics, UndampedLatticeHasNoSecularEnergyDrift) {
  Simulation sim;
  sim.set_linear(test::linear(1e6, 4e5, 0.5));
  sim.set_damping(0.0);
  // square grid of discs 2 mm apart, all neighbours bonded (strengths out of reach); the
  // vibration (~0.1 mm) never closes the gap, so the linear contacts, whose on/off kink breaks
  // Verlet's energy conservation, stay out of the test
  test::grid_packing(sim, 12, 12, 2.0, 0.999, 0.999, 0.0, 1);
  std::vector<Tag> a, b;
  sim.pairs_within_gap(2.1e-3, a, b);
  BondParams p;
  p.kn = 1e6;  // Pa/m: k̄n·Ā = 2e6 N/m
  p.ks = 4e5;
  p.ten = p.coh = 1e30;
  sim.add_parallel_bonds(a, b, std::vector<BondParams>(a.size(), p),
                         std::vector<Real>(a.size(), 1.0));
  std::mt19937_64 rng(4);
  std::normal_distribution<Real> nv(0.0, 1e-3);
  for (Index k = 0; k < sim.state.particles.size(); ++k) {
    sim.state.particles.vel.row(k) = Vec2(nv(rng), nv(rng)).transpose();
    sim.state.particles.spin[k] = nv(rng);
  }
  sim.set_skin(0.5);
  sim.refresh();
  sim.set_timestep(0.5 * sim.stability_limit());
  sim.run(1);
  std::vector<Real> t, e;
  Real kin = 0.0;
  for (int s = 0; s < 100000; s += 10) {
    sim.run(10);
    t.push_back(static_cast<Real>(sim.step()));
    e.push_back(sim.energy().kinetic + sim.energy().strain + sim.energy().strain_bond);
    kin += sim.energy().kinetic;
  }
  const std::size_t n = e.size();
  Real mt = 0, me = 0;
  for (std::size_t k = 0; k < n; ++k) mt += t[k] / n, me += e[k] / n;
  Real sxy = 0, sxx = 0, var = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (t[k] - mt) * (e[k] - me);
    sxx += (t[k] - mt) * (t[k] - mt);
    var += (e[k] - me) * (e[k] - me) / n;
  }
  const Real slope = sxy / sxx;
  EXPECT_EQ(sim.cracks().size(), 0u);
  EXPECT_LT(std::abs(slope), 1e-6 * me);        // the criterion, per step
  EXPECT_LT(std::abs(slope) * 1e5, 1e-3 * me);  // and over the whole run
  EXPECT_LT(std::sqrt(var), 0.05 * me);         // inside the Verlet band at half the limit
  EXPECT_GT(kin / n, 0.2 * me);  // a real vibration: energy moves between kinetic and strain
}
