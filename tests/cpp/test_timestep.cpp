// Timestep: the Gershgorin bound against exact eigenvalues, refusal above the limit, NaN stop.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fixtures.hpp"
#include "gbm/core/errors.hpp"

using namespace gbm;

namespace {
// Two equal discs (R 1 mm, 2500 kg/m³) overlapping by 10 µm along x.
void add_two_discs_on_axis(Simulation& sim) {
  Vec2Array p(2, 2);
  p << 0.0, 0.0, 1.99e-3, 0.0;
  sim.add_discs(p, RealArray::Constant(2, 1e-3), RealArray::Constant(2, 2500.0));
}
}  // namespace

TEST(Timestep, BoundIsExactForTwoDiscsOnAnAxis) {
  Simulation sim;
  const Real kn = 1e6;
  sim.set_linear(test::linear(kn, 0.0, 0.0));
  add_two_discs_on_axis(sim);
  const Real m = sim.state.particles.mass[0];
  // exact: ω² = 2kn/m (reduced mass m/2), Δt_crit = 2/ω
  EXPECT_NEAR(sim.stability_limit(), 2.0 / std::sqrt(2.0 * kn / m), 1e-12);
  EXPECT_NEAR(sim.timestep(), 0.8 * 2.0 / std::sqrt(2.0 * kn / m), 1e-12);
}

TEST(Timestep, BoundIsBelowTheTrueLimitWithShear) {
  // two equal discs with kn, ks: the shear mode has ω² = ks·(2/m + 2R²/I) = 6ks/m
  Simulation sim;
  const Real kn = 1e6, ks = 1e6;
  sim.set_linear(test::linear(kn, ks, 0.5));
  add_two_discs_on_axis(sim);
  const Real m = sim.state.particles.mass[0];
  const Real exact = 2.0 / std::sqrt(6.0 * ks / m);
  EXPECT_LE(sim.stability_limit(), exact);
  EXPECT_GT(sim.stability_limit(), 0.8 * exact);  // and not needlessly small
}

TEST(Timestep, UserTimestepAboveLimitIsRefused) {
  Simulation sim;
  sim.set_linear(test::linear(1e6, 4e5, 0.5));
  test::grid_packing(sim, 10, 10, 1.95, 0.95, 1.05, 0.02, 4);
  const Real lim = sim.stability_limit();
  try {
    sim.set_timestep(1.2 * lim);
    FAIL() << "a timestep of 1.2x the limit was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("timestep"), std::string::npos);
    EXPECT_NE(msg.find("stability limit"), std::string::npos);
  }
  EXPECT_EQ(sim.model.timestep, 0.0);  // still automatic
  sim.set_timestep(0.95 * lim);
  EXPECT_EQ(sim.timestep(), 0.95 * lim);
}

TEST(Timestep, NinetyFivePercentOfTheLimitIsStableUndamped) {
  Simulation sim;
  test::relaxed_box_packing(sim, test::linear(1e6, 4e5, 0.5), 0.02, 3);
  sim.set_timestep(0.95 * sim.stability_limit());
  sim.run(10);
  const Real e0 = test::mechanical(sim);
  sim.run(20000);
  EXPECT_LT(test::mechanical(sim), 1.5 * e0);  // bounded, no exponential growth
  EXPECT_LT(sim.max_timestep_ratio(), 1.5);
}

TEST(Timestep, FarAboveTheLimitMidRunStops) {
  // a fixed timestep set while the discs are apart becomes unstable once they meet
  Simulation sim;
  sim.set_linear(test::linear(1e6, 0.0, 0.0));
  sim.set_damping(0.0);
  Vec2Array p(2, 2);
  p << 0.0, 0.0, 3e-3, 0.0;
  sim.add_discs(p, RealArray::Constant(2, 1e-3), RealArray::Constant(2, 2500.0));
  sim.set_skin(1e-4);
  sim.set_timestep(1e-3);  // nothing in range: no limit applies yet
  sim.state.particles.vel(0, 0) = 1.0;
  EXPECT_THROW(sim.run(10), SimulationError);
  EXPECT_EQ(sim.model.timestep, 0.0);  // back to automatic
}

TEST(Timestep, NonFiniteStateStopsTheRunNamingTheParticle) {
  Simulation sim;
  sim.set_linear(test::linear(1e6, 4e5, 0.5));
  test::grid_packing(sim, 4, 4, 2.0, 0.9, 1.0, 0.0, 1);
  sim.run(5);
  sim.state.particles.vel(5, 0) = std::numeric_limits<Real>::quiet_NaN();
  try {
    sim.run(10);
    FAIL() << "NaN velocity was not detected";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tag 5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step"), std::string::npos) << msg;
  }
}

TEST(Timestep, UnitMassRowsOfTwoDiscsOnAnAxis) {
  // unit masses, inertia R²/2: the normal spring's b = (1, 0, 0, 1, 0, 0), so row x = kn·1·2; the
  // shear spring's b̃ = (0, 1, √2, 0, 1, √2) (lever arm R over √(R²/2)), ‖b̃‖₁ = 2 + 2√2
  Simulation sim;
  const Real kn = 1e6, ks = 4e5;
  sim.set_linear(test::linear(kn, ks, 0.5));
  add_two_discs_on_axis(sim);
  const std::vector<Real> rows = sim.unit_mass_stiffness();
  ASSERT_EQ(rows.size(), 6u);
  const Real norm1 = 2.0 + 2.0 * std::sqrt(2.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(rows[3 * k + 0], 2.0 * kn, 1e-9 * kn);
    EXPECT_NEAR(rows[3 * k + 1], ks * norm1, 1e-9 * kn);
    EXPECT_NEAR(rows[3 * k + 2], ks * std::sqrt(2.0) * norm1, 1e-9 * kn);
  }
  // equal discs: the engine's rows are the unit-mass rows over m, so its bound follows from them
  const Real m = sim.state.particles.mass[0];
  const Real expected = 2.0 / std::sqrt(rows[2] / m);
  EXPECT_NEAR(sim.stability_limit(), expected, 1e-12 * expected);
}

TEST(Timestep, UnitMassRowsLeaveFixedDofsOutAndTheEngineBoundAlone) {
  Simulation sim;
  sim.set_linear(test::linear(1e6, 4e5, 0.5));
  test::grid_packing(sim, 6, 6, 1.95, 0.95, 1.05, 0.02, 4);
  const Real before = sim.stability_limit();
  sim.set_fixity({0}, 7);
  const Real fixed = sim.stability_limit();
  const std::vector<Real> rows = sim.unit_mass_stiffness();
  EXPECT_EQ(rows[0], 0.0);
  EXPECT_EQ(rows[1], 0.0);
  EXPECT_EQ(rows[2], 0.0);
  EXPECT_GT(rows[3 * 7], 0.0);
  EXPECT_EQ(sim.stability_limit(), fixed);  // reading the rows does not touch the engine's bound
  EXPECT_GE(fixed, before);                 // a fixed DOF only removes terms
}
