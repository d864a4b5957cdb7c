// Cell list + Verlet list against brute force, including after moves that force rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "fixtures.hpp"
#include "gbm/contacts/neighbor_list.hpp"

using namespace gbm;

namespace {
std::set<std::pair<Index, Index>> as_set(const std::vector<Index>& a, const std::vector<Index>& b) {
  std::set<std::pair<Index, Index>> s;
  for (std::size_t k = 0; k < a.size(); ++k) s.emplace(a[k], b[k]);
  return s;
}

void random_discs(int n, unsigned seed, Real box, Vec2Array& pos, RealArray& rad) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> ux(0.0, box), ur(1.0, 1.66);
  pos.resize(n, 2);
  rad.resize(n);
  for (int k = 0; k < n; ++k) {
    pos(k, 0) = ux(rng);
    pos(k, 1) = 0.5 * ux(rng);
    rad[k] = ur(rng);
  }
}
}  // namespace

TEST(NeighborList, MatchesBruteForceOnPolydisperseSets) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Vec2Array pos;
    RealArray rad;
    random_discs(1500, seed, 120.0, pos, rad);
    for (Real skin : {0.0, 0.2, 1.0}) {
      CellGrid grid;
      std::vector<Index> a, b, c, d;
      build_pairs(pos, rad, skin, grid, a, b);
      brute_force_pairs(pos, rad, skin, c, d);
      const auto fast = as_set(a, b);
      EXPECT_EQ(fast.size(), a.size()) << "a pair was listed twice";
      EXPECT_EQ(fast, as_set(c, d)) << "seed " << seed << " skin " << skin;
      for (std::size_t k = 0; k < a.size(); ++k) EXPECT_LT(a[k], b[k]);
    }
  }
}

TEST(NeighborList, OutlierDoesNotBlowUpTheGrid) {
  Vec2Array pos;
  RealArray rad;
  random_discs(400, 7, 40.0, pos, rad);
  pos(0, 0) = 1e9;  // far away: the cell count is capped, pairs must still be exact
  CellGrid grid;
  std::vector<Index> a, b, c, d;
  build_pairs(pos, rad, 0.3, grid, a, b);
  brute_force_pairs(pos, rad, 0.3, c, d);
  EXPECT_LE(static_cast<double>(grid.nx) * grid.ny, 4.0 * 400 + 64.0 + 2.0 * (grid.nx + grid.ny));
  EXPECT_EQ(as_set(a, b), as_set(c, d));
}

TEST(NeighborList, SimulationNeverMissesAContactAcrossRebuilds) {
  Simulation sim;
  sim.set_linear(test::linear(1e5, 4e4, 0.5));
  sim.set_damping(0.0);
  test::grid_packing(sim, 20, 20, 2.2, 0.9, 1.1, 0.3, 11);
  std::mt19937_64 rng(3);
  std::normal_distribution<Real> nv(0.0, 0.05);
  for (Index k = 0; k < sim.state.particles.size(); ++k)
    sim.state.particles.vel.row(k) = Vec2(nv(rng), nv(rng)).transpose();
  sim.set_skin(0.2);
  sim.refresh();
  const auto rebuilds0 = sim.n_rebuilds();
  for (int block = 0; block < 40; ++block) {
    sim.run(50);
    // every overlapping pair must be in the Verlet list
    std::vector<Index> c, d;
    brute_force_pairs(sim.state.particles.pos, sim.state.particles.radius, 0.0, c, d);
    const auto listed = as_set(sim.contacts().i, sim.contacts().j);
    for (std::size_t k = 0; k < c.size(); ++k)
      ASSERT_TRUE(listed.count({c[k], d[k]})) << "missed contact " << c[k] << "-" << d[k];
    // and each listed contact carries force exactly when it overlaps
    const auto& C = sim.contacts();
    for (Index k = 0; k < C.size(); ++k) {
      const Real dist =
          (sim.state.particles.pos.row(C.j[k]) - sim.state.particles.pos.row(C.i[k])).norm();
      const bool overlap =
          dist < sim.state.particles.radius[C.i[k]] + sim.state.particles.radius[C.j[k]];
      ASSERT_EQ(overlap, C.fn[k] > 0.0);
    }
  }
  EXPECT_GT(sim.n_rebuilds() - rebuilds0, 5) << "the moves should have forced rebuilds";
}

TEST(NeighborList, ShearHistorySurvivesRebuild) {
  Simulation sim;
  sim.set_linear(test::linear(1e5, 4e4, 0.5));
  test::grid_packing(sim, 10, 10, 1.9, 0.95, 1.05, 0.05, 5);
  for (Index k = 0; k < sim.state.particles.size(); ++k)
    sim.state.particles.spin[k] = (k % 2 ? 0.01 : -0.01);
  sim.run(20);
  std::map<std::uint64_t, Real> before;
  const auto& C = sim.contacts();
  for (Index k = 0; k < C.size(); ++k)
    if (C.fs[k] != 0.0) before[C.key[k]] = C.fs[k];
  ASSERT_GT(before.size(), 10u);
  sim.invalidate_lists();  // force a rebuild with no motion
  sim.refresh();
  std::size_t found = 0;
  for (Index k = 0; k < C.size(); ++k) {
    auto it = before.find(C.key[k]);
    if (it == before.end()) continue;
    EXPECT_EQ(C.fs[k], it->second);
    ++found;
  }
  EXPECT_EQ(found, before.size());
}
