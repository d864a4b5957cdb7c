// FIRE minimisation (gbm/integrate/fire.hpp): a closed-form equilibrium, fewer steps than local
// damping on a jammed packing, thread-count independence, fixed components, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

using namespace gbm;

namespace {

// nx × ny jittered discs (R 0.95–1.05 m on a 1.9 m grid, so neighbours overlap) in a box that
// squeezes them: a jammed, frictionless packing far from equilibrium.
void squeezed_packing(Simulation& sim, int nx, int ny) {
  sim.set_linear(test::linear(1e6, 0.0, 0.0));
  test::grid_packing(sim, nx, ny, 1.9, 0.95, 1.05, 0.3, 7);
  test::box_walls(sim, -0.9, (nx - 1) * 1.9 + 0.9, -0.9, (ny - 1) * 1.9 + 0.9);
}

// Local damping's steps to a force ratio below tol, checked every `every` steps as minimize does.
std::int64_t damped_steps(Simulation& sim, Real tol, std::int64_t cap, std::int64_t every) {
  std::int64_t done = 0;
  while (done < cap) {
    sim.run(every);
    done += every;
    if (sim.force_ratio() < tol) break;
  }
  return done;
}

}  // namespace

TEST(Fire, DiscBetweenTwoWallsComesToTheMidpoint) {
  // overlap δ on both walls at the midpoint; started 0.3 δ off it. The force ratio is then
  // 2|e|/δ for an offset e (unbalanced 2 kn |e|, mean wall-contact force kn δ), so a tolerance
  // τ bounds |e| by τ δ / 2
  Simulation sim;
  const Real kn = 1e7, R = 2e-3, delta = 1e-5, tol = 1e-9;
  const Real gap = 2.0 * R - 2.0 * delta;
  sim.set_linear(test::linear(kn, 0.0, 0.0));
  Vec2Array p(1, 2);
  p << 0.5 * gap + 0.3 * delta, 0.0;
  sim.add_discs(p, RealArray::Constant(1, R), RealArray::Constant(1, 2650.0));
  sim.add_wall(Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2::Zero(), 0.0);
  sim.add_wall(Vec2(gap, 0.0), Vec2(-1.0, 0.0), Vec2::Zero(), 0.0);
  const std::int64_t steps = sim.minimize(tol, 100000, 1);
  EXPECT_LT(steps, 100000);
  EXPECT_LT(sim.force_ratio(), tol);
  EXPECT_LE(std::abs(sim.state.particles.pos(0, 0) - 0.5 * gap), 0.5 * tol * delta);
}

TEST(Fire, ReachesEquilibriumInFewerStepsThanLocalDamping) {
  // on this squeezed grid FIRE took 1,250 steps and local damping 1,850 (checked every 50): a
  // broken rule (a sign, the mixing, the stop) shows as more steps or no equilibrium at all
  Simulation fire, damped;
  squeezed_packing(fire, 20, 20);
  squeezed_packing(damped, 20, 20);
  damped.set_damping(0.7);
  const Real tol = 1e-4;
  const std::int64_t cap = 200000;
  const std::int64_t n_fire = fire.minimize(tol, cap, 50);
  const std::int64_t n_damped = damped_steps(damped, tol, cap, 50);
  std::printf("steps to force ratio %.0e: FIRE %lld, local damping 0.7 %lld\n", tol,
              static_cast<long long>(n_fire), static_cast<long long>(n_damped));
  EXPECT_LT(fire.force_ratio(), tol);
  EXPECT_LT(n_fire, n_damped);
  EXPECT_EQ(fire.model.damping, 0.7);  // the default, back after the minimisation
}

TEST(Fire, SameResultForAnyThreadCount) {
  // 1,600 discs: two fixed chunks of the power sums, so the threads split real work
  Simulation one, two;
  squeezed_packing(one, 40, 40);
  squeezed_packing(two, 40, 40);
  one.set_num_threads(1);
  two.set_num_threads(2);
  EXPECT_EQ(one.minimize(1e-3, 1000, 100), two.minimize(1e-3, 1000, 100));
  for (Index k = 0; k < one.state.particles.size(); ++k) {
    ASSERT_EQ(one.state.particles.pos(k, 0), two.state.particles.pos(k, 0));
    ASSERT_EQ(one.state.particles.pos(k, 1), two.state.particles.pos(k, 1));
    ASSERT_EQ(one.state.particles.vel(k, 0), two.state.particles.vel(k, 0));
    ASSERT_EQ(one.state.particles.vel(k, 1), two.state.particles.vel(k, 1));
    ASSERT_EQ(one.state.particles.spin[k], two.state.particles.spin[k]);
  }
}

TEST(Fire, FixedComponentKeepsItsVelocity) {
  Simulation sim;
  squeezed_packing(sim, 6, 6);
  sim.state.particles.vel(0, 0) = 0.01;
  sim.set_fixity({0}, kFixVx);
  sim.minimize(1e-6, 2000, 100);
  EXPECT_EQ(sim.state.particles.vel(0, 0), 0.01);
}

TEST(Fire, BadInputNamesTheField) {
  Simulation sim;
  squeezed_packing(sim, 3, 3);
  EXPECT_THROW(sim.minimize(0.0, 10, 1), InputError);
  EXPECT_THROW(sim.minimize(std::nan(""), 10, 1), InputError);
  EXPECT_THROW(sim.minimize(1e-3, -1, 1), InputError);
  EXPECT_THROW(sim.minimize(1e-3, 10, 0), InputError);
  try {
    sim.minimize(1e-3, 10, 0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("check_every = 0"), std::string::npos);
  }
}
