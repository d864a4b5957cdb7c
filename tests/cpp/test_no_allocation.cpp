// "No allocation inside a step": a steady run (no list rebuild that grows a table) must not call
// the allocator at all. Counted by replacing the global operator new in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fixtures.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC cannot see that operator new above is malloc: its mismatch warning is a false positive
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace gbm {
namespace {

TEST(NoAllocation, SteadySteppingDoesNotAllocate) {
  Simulation sim;
  sim.set_linear(test::linear(1e8, 4e7, 0.5));
  test::grid_packing(sim, 20, 20, 2.0, 0.98, 1.02, 0.01, 3);
  test::box_walls(sim, -1.0, 39.0, -1.0, 39.0);
  std::vector<Tag> a, b;
  sim.pairs_within_gap(0.2, a, b);
  const std::size_t half = a.size() / 2;
  BondParams bp{1e8, 4e7, 1e12, 1e12, 0.5, 1.0};
  sim.add_parallel_bonds(std::vector<Tag>(a.begin(), a.begin() + half),
                         std::vector<Tag>(b.begin(), b.begin() + half),
                         std::vector<BondParams>(half, bp), std::vector<Real>(half, 1.0));
  const std::size_t nj = a.size() - half;
  std::vector<Vec2> normal(nj, Vec2(1.0, 0.0));
  for (std::size_t k = 0; k < nj; ++k) {
    const Vec2 d = (sim.state.particles.pos.row(sim.state.particles.index_of(b[half + k])) -
                    sim.state.particles.pos.row(sim.state.particles.index_of(a[half + k])))
                       .transpose();
    normal[k] = d.normalized();
  }
  JointParams jp{1e8, 4e7, 0.5, 0.0, 1e12, 1e12, 0.5};
  sim.add_smooth_joints(std::vector<Tag>(a.begin() + half, a.end()),
                        std::vector<Tag>(b.begin() + half, b.end()),
                        std::vector<JointParams>(nj, jp), std::vector<Real>(nj, 1.0), normal,
                        std::vector<std::uint8_t>(nj, 1));
  sim.set_skin(0.5);  // the discs vibrate by far less: no rebuild while counting
  for (Index k = 0; k < sim.state.particles.size(); ++k)
    sim.state.particles.vel.row(k) = Vec2(1e-3 * ((k % 7) - 3), 1e-3 * ((k % 5) - 2)).transpose();
  sim.invalidate_forces();
  const long at_start = g_allocations.load();
  sim.run(200);  // warm-up: lists built, scratch buffers sized, thread pool started
  EXPECT_GT(g_allocations.load() - at_start, 0) << "the counter must see the first list build";
  for (int threads : {1, 2}) {
    sim.set_num_threads(threads);
    sim.run(50);
    const auto rebuilds = sim.n_rebuilds();
    const long before = g_allocations.load();
    sim.run(2000);
    EXPECT_EQ(sim.n_rebuilds(), rebuilds) << "the count must not include a rebuild";
    EXPECT_EQ(g_allocations.load() - before, 0) << threads << " thread(s)";
  }
}

}  // namespace
}  // namespace gbm
