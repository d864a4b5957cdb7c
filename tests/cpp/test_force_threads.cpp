// The force phase on threads (Simulation::compute_forces): each link family's pass splits its
// links into chunks shared by the threads, and each thread adds its count of failed links to its
// family's total. On a scene where links of every family break, 2 threads must give the 1-thread
// run bit for bit, and every failed link must have its crack event, logged at the step it failed
// (a lost count would leave a crack unlogged, or logged a step late).
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "fixtures.hpp"

namespace gbm {
namespace {

// 64 × 64 discs (4 chunks of particles, about 8,000 neighbour pairs: 2–3 chunks per family),
// the neighbour pairs bonded in turn by a parallel bond, a smooth joint and a flat joint, in a
// box, and given random velocities of about 3 m/s: a link breaks at about 0.02 m of relative
// motion, so links of every family break over the first steps, and more as the discs collide.
void breaking_grid(Simulation& sim) {
  sim.set_linear(test::linear(1e8, 4e7, 0.5));
  test::grid_packing(sim, 64, 64, 2.0, 0.98, 1.02, 0.01, 11);
  test::box_walls(sim, -1.0, 127.0, -1.0, 127.0);
  std::vector<Tag> a, b;
  sim.pairs_within_gap(0.2, a, b);
  std::array<std::vector<Tag>, 3> fa, fb;
  for (std::size_t k = 0; k < a.size(); ++k) fa[k % 3].push_back(a[k]), fb[k % 3].push_back(b[k]);
  const std::size_t nb = fa[0].size(), nj = fa[1].size(), nf = fa[2].size();
  sim.add_parallel_bonds(fa[0], fb[0],
                         std::vector<BondParams>(nb, BondParams{1e8, 4e7, 2e6, 4e6, 0.5, 1.0}),
                         std::vector<Real>(nb, 1.0));
  const ParticleState& P = sim.state.particles;
  std::vector<Vec2> normal;
  for (std::size_t k = 0; k < nj; ++k)
    normal.push_back((P.pos.row(P.index_of(fb[1][k])) - P.pos.row(P.index_of(fa[1][k])))
                         .transpose()
                         .normalized());
  sim.add_smooth_joints(
      fa[1], fb[1], std::vector<JointParams>(nj, JointParams{1e8, 4e7, 0.5, 0.0, 1e6, 2e6, 0.5}),
      std::vector<Real>(nj, 1.0), normal, std::vector<std::uint8_t>(nj, 1));
  sim.add_flat_joints(
      fa[2], fb[2], std::vector<FlatJointParams>(nf, FlatJointParams{1e8, 4e7, 2e6, 4e6, 0.5, 0.5}),
      std::vector<std::int32_t>(nf, 2), std::vector<Real>(nf, 1.0), std::vector<Real>(nf, 0.0),
      std::vector<std::uint8_t>(nf, 1));
  std::mt19937_64 rng(5);
  std::normal_distribution<Real> v(0.0, 3.0);
  for (Index k = 0; k < P.size(); ++k) sim.state.particles.vel.row(k) = Vec2(v(rng), v(rng));
  sim.invalidate_forces();
}

struct Loaded {
  Simulation sim;
  Index bonds0 = 0;  ///< parallel bonds installed (failed ones are compacted away)
};

void load(Loaded& r, int threads, int steps) {
  breaking_grid(r.sim);
  r.bonds0 = r.sim.bonds().size();
  r.sim.set_num_threads(threads);
  r.sim.run(steps);
}

/// Crack events of `family` in the log.
Index cracks_of(const Simulation& s, CrackFamily family) {
  Index n = 0;
  for (const CrackEvent& e : s.cracks()) n += e.family == family;
  return n;
}

TEST(ForcePhaseThreads, TwoThreadsGiveOneThreadsRunAndEveryFailedLinkItsCrack) {
  constexpr int kSteps = 600;
  Loaded one, two;
  load(one, 1, kSteps);
  load(two, 2, kSteps);
  ASSERT_GT(one.sim.contacts().size(), 2 * 1024);  // several chunks per family
  ASSERT_GT(one.sim.joints().size(), 2 * 1024);
  ASSERT_GT(one.sim.flat_joints().size(), 2 * 1024);

  for (const Loaded* r : {&one, &two}) {
    const Simulation& s = r->sim;
    Index bonded = 0;
    for (Index b = 0; b < s.bonds().size(); ++b) bonded += s.bonds().state[b] == kBonded;
    Index joints_broke = 0;
    for (Index q = 0; q < s.joints().size(); ++q)
      joints_broke += s.joints().vars[q].state == kJointBrokeTension ||
                      s.joints().vars[q].state == kJointBrokeShear;
    Index elements_broke = 0;
    for (Index q = 0; q < s.flat_joints().size(); ++q)
      for (int e = 0; e < s.flat_joints().geometry[q].n; ++e) {
        const auto st = s.flat_joints().vars[q].state[e];
        elements_broke += st == kFlatBrokeTension || st == kFlatBrokeShear;
      }
    EXPECT_GT(r->bonds0 - bonded, 10);  // links of every family broke
    EXPECT_GT(joints_broke, 10);
    EXPECT_GT(elements_broke, 10);
    EXPECT_EQ(cracks_of(s, kParallelBond), r->bonds0 - bonded);
    EXPECT_EQ(cracks_of(s, kSmoothJoint), joints_broke);
    EXPECT_EQ(cracks_of(s, kFlatJoint), elements_broke);
  }

  const Simulation &x = one.sim, &y = two.sim;
  ASSERT_EQ(x.particles().size(), y.particles().size());
  for (Index k = 0; k < x.particles().size(); ++k) {
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(x.particles().pos(k, a), y.particles().pos(k, a)) << "row " << k;
      ASSERT_EQ(x.particles().force(k, a), y.particles().force(k, a)) << "row " << k;
    }
    ASSERT_EQ(x.particles().moment[k], y.particles().moment[k]) << "row " << k;
  }
  ASSERT_EQ(x.cracks().size(), y.cracks().size());
  for (std::size_t k = 0; k < x.cracks().size(); ++k) {
    const CrackEvent &p = x.cracks()[k], &q = y.cracks()[k];
    EXPECT_EQ(p.step, q.step) << "crack " << k;
    EXPECT_EQ(p.family, q.family) << "crack " << k;
    EXPECT_EQ(p.tag_a, q.tag_a) << "crack " << k;
    EXPECT_EQ(p.tag_b, q.tag_b) << "crack " << k;
    EXPECT_EQ(p.energy, q.energy) << "crack " << k;
  }
  EXPECT_EQ(x.energy().dissipated_bond, y.energy().dissipated_bond);
}

}  // namespace
}  // namespace gbm
