// The integration phase: its untracked pass (energy tracking off, vectorised, written with
// selects) against the tracked one, which keeps the scalar loop with branches: the same motion bit
// for bit, and the same non-finite check.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "fixtures.hpp"

using namespace gbm;

namespace {

/// 50 × 50 discs (2,500 rows: three chunks of the kick, the last partial) in a box, under
/// gravity and local damping, with random velocities and spins, and every combination of the
/// three fixity bits on some rows of the first two chunks (a fixed component keeps its
/// velocity); the third has none (the pass that skips the fixity bytes).
void scene(Simulation& sim, bool track, int threads) {
  sim.set_linear(test::linear(1e5, 4e4, 0.4));
  sim.set_damping(0.7);
  sim.set_gravity(Vec2(0.3, -9.81));
  sim.set_track_energy(track);
  sim.set_num_threads(threads);
  test::grid_packing(sim, 50, 50, 1.9, 0.9, 1.1, 0.1, 7);
  test::box_walls(sim, -1.0, 49 * 1.9 + 1.0, -1.0, 49 * 1.9 + 1.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<Real> nv(0.0, 0.5);
  ParticleState& P = sim.state.particles;
  for (Index k = 0; k < P.size(); ++k) {
    P.vel.row(k) = Vec2(nv(rng), nv(rng)).transpose();
    P.spin[k] = nv(rng);
  }
  for (int flags = 1; flags < 8; ++flags) sim.set_fixity({13 * flags, 1024 + 97 * flags}, flags);
}

/// How many of the positions, velocities, rotations and spins of a and b differ in any bit
/// (== on doubles: no NaN here, and ±0 are told apart by the sign bit test).
int differences(const Simulation& a, const Simulation& b) {
  const ParticleState &A = a.particles(), &B = b.particles();
  const auto differ = [](Real x, Real y) { return x != y || std::signbit(x) != std::signbit(y); };
  int n = 0;
  for (Index k = 0; k < A.size(); ++k) {
    for (int c = 0; c < 2; ++c)
      n += differ(A.pos(k, c), B.pos(k, c)) + differ(A.vel(k, c), B.vel(k, c));
    n += differ(A.rot[k], B.rot[k]) + differ(A.spin[k], B.spin[k]);
  }
  return n;
}

/// The message of the SimulationError that one step of `sim` throws ("" if none).
std::string error_of_one_step(Simulation& sim) {
  try {
    sim.run(1);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Integrate, UntrackedPassIsTheTrackedOneBitForBit) {
  for (int threads : {1, 2}) {
    Simulation start, tracked, untracked;
    scene(start, true, threads);
    scene(tracked, true, threads);
    scene(untracked, false, threads);
    ASSERT_EQ(differences(tracked, untracked), 0) << "the scenes must start the same";
    tracked.run(400);
    untracked.run(400);
    EXPECT_EQ(differences(tracked, untracked), 0) << threads << " thread(s)";
    // the scene moves (a pass that did nothing would also agree): nearly every value changed
    EXPECT_GT(differences(tracked, start), 6 * 2500 - 100);
  }
}

TEST(Integrate, FixedComponentsKeepTheirVelocityUntracked) {
  Simulation sim;
  scene(sim, false, 2);
  const ParticleState& P = sim.particles();
  std::vector<Real> vx, vy, w;
  for (int flags = 1; flags < 8; ++flags) {
    const Index k = 1024 + 97 * flags;
    vx.push_back(P.vel(k, 0)), vy.push_back(P.vel(k, 1)), w.push_back(P.spin[k]);
  }
  sim.run(200);
  for (int flags = 1; flags < 8; ++flags) {
    const Index k = 1024 + 97 * flags;
    const std::size_t s = static_cast<std::size_t>(flags - 1);
    EXPECT_EQ(P.vel(k, 0) == vx[s], (flags & kFixVx) != 0) << "row " << k;
    EXPECT_EQ(P.vel(k, 1) == vy[s], (flags & kFixVy) != 0) << "row " << k;
    EXPECT_EQ(P.spin[k] == w[s], (flags & kFixSpin) != 0) << "row " << k;
  }
}

TEST(Integrate, NonFiniteVelocityNamesTheSameRowTrackedOrNot) {
  for (bool track : {true, false}) {
    Simulation sim;
    scene(sim, track, 2);
    sim.run(5);
    ParticleState& P = sim.state.particles;
    P.vel(40, 1) = std::numeric_limits<Real>::quiet_NaN();    // the first chunk
    P.spin[1500] = std::numeric_limits<Real>::infinity();     // the second
    P.pos(2300, 0) = -std::numeric_limits<Real>::infinity();  // the third (no fixed row): largest
    const std::string message = error_of_one_step(sim);
    EXPECT_NE(message.find("(row 2300)"), std::string::npos)
        << "track " << track << ": " << message;
  }
}
