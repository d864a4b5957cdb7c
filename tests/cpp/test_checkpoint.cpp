// Checkpoint and restart: N steps + save + load into a fresh Simulation + N steps must equal 2N
// steps exactly (every state array, bit for bit), through a scene with bonds and joints that
// break, a moving wall, a servo wall and list rebuilds. A damaged checkpoint is refused with
// the state left untouched.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fixtures.hpp"
#include "gbm/core/errors.hpp"
#include "gbm/io/hdf5_file.hpp"

namespace gbm {
namespace {

// 10 × 10 bonded grid squeezed by a moving top wall and a servo side wall: bonds on even
// pairs, bonded joints on odd ones, strengths low enough that some break early.
void breaking_scene(Simulation& sim) {
  sim.set_linear(test::linear(1e8, 4e7, 0.5));
  test::grid_packing(sim, 10, 10, 2.0, 0.98, 1.02, 0.01, 7);
  test::box_walls(sim, -1.0, 19.0, -1.0, 19.0);
  sim.state.walls[3].velocity = Vec2(0.0, -0.5);
  sim.state.walls[1].servo = true;
  sim.state.walls[1].servo_force = 1e6;
  sim.state.walls[1].servo_vmax = 0.2;
  std::vector<Tag> a, b;
  sim.pairs_within_gap(0.2, a, b);
  std::vector<Tag> ba, bb, ja, jb;
  for (std::size_t k = 0; k < a.size(); ++k)
    ((k % 2) ? ja : ba).push_back(a[k]), ((k % 2) ? jb : bb).push_back(b[k]);
  BondParams bp{1e8, 4e7, 2e6, 4e6, 0.5, 1.0};
  sim.add_parallel_bonds(ba, bb, std::vector<BondParams>(ba.size(), bp),
                         std::vector<Real>(ba.size(), 1.0));
  JointParams jp{1e8, 4e7, 0.5, 0.05, 1e6, 2e6, 0.5};
  std::vector<Vec2> normal;
  for (std::size_t k = 0; k < ja.size(); ++k) {
    const Vec2 d = (sim.state.particles.pos.row(sim.state.particles.index_of(jb[k])) -
                    sim.state.particles.pos.row(sim.state.particles.index_of(ja[k])))
                       .transpose();
    normal.push_back(Vec2(d.x() + 0.2 * d.y(), d.y() - 0.2 * d.x()).normalized());
  }
  sim.add_smooth_joints(ja, jb, std::vector<JointParams>(ja.size(), jp),
                        std::vector<Real>(ja.size(), 1.0), normal,
                        std::vector<std::uint8_t>(ja.size(), 1));
}

void expect_same(const Simulation& x, const Simulation& y) {
  ASSERT_EQ(x.particles().size(), y.particles().size());
  EXPECT_EQ(x.step(), y.step());
  EXPECT_EQ(x.time(), y.time());
  for (Index k = 0; k < x.particles().size(); ++k) {
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(x.particles().pos(k, a), y.particles().pos(k, a)) << "row " << k;
      ASSERT_EQ(x.particles().vel(k, a), y.particles().vel(k, a)) << "row " << k;
      ASSERT_EQ(x.particles().force(k, a), y.particles().force(k, a)) << "row " << k;
    }
    ASSERT_EQ(x.particles().spin[k], y.particles().spin[k]);
    ASSERT_EQ(x.particles().rot[k], y.particles().rot[k]);
    ASSERT_EQ(x.particles().moment[k], y.particles().moment[k]);
  }
  ASSERT_EQ(x.bonds().size(), y.bonds().size());
  for (Index b = 0; b < x.bonds().size(); ++b) ASSERT_EQ(x.bonds().fn[b], y.bonds().fn[b]);
  ASSERT_EQ(x.joints().size(), y.joints().size());
  for (Index q = 0; q < x.joints().size(); ++q) {
    ASSERT_EQ(x.joints().vars[q].un, y.joints().vars[q].un);
    ASSERT_EQ(x.joints().vars[q].fs, y.joints().vars[q].fs);
    ASSERT_EQ(x.joints().vars[q].state, y.joints().vars[q].state);
  }
  ASSERT_EQ(x.cracks().size(), y.cracks().size());
  for (std::size_t k = 0; k < x.cracks().size(); ++k) {
    EXPECT_EQ(x.cracks()[k].step, y.cracks()[k].step);
    EXPECT_EQ(x.cracks()[k].x, y.cracks()[k].x);
  }
  ASSERT_EQ(x.walls().size(), y.walls().size());
  for (std::size_t w = 0; w < x.walls().size(); ++w) {
    EXPECT_EQ(x.walls()[w].point, y.walls()[w].point);
    EXPECT_EQ(x.walls()[w].velocity, y.walls()[w].velocity);
    EXPECT_EQ(x.walls()[w].force, y.walls()[w].force);
  }
  EXPECT_EQ(x.energy().dissipated_damping, y.energy().dissipated_damping);
  EXPECT_EQ(x.energy().dissipated_bond, y.energy().dissipated_bond);
  EXPECT_EQ(x.energy().work_boundary, y.energy().work_boundary);
  EXPECT_EQ(x.n_rebuilds(), y.n_rebuilds());
}

TEST(Checkpoint, RestartContinuesBitForBit) {
  Simulation whole, first;
  breaking_scene(whole);
  breaking_scene(first);
  constexpr int kSteps = 1500;
  whole.run(2 * kSteps);
  first.run(kSteps);
  io::FileContents c;
  first.save_state(c, "engine/");
  const std::string path = ::testing::TempDir() + "gbm_checkpoint_test.h5";
  io::write_file(path, c);
  Simulation restored;
  restored.set_num_threads(2);  // the thread count is not state: results must not change
  restored.load_state(io::read_file(path), "engine/");
  std::remove(path.c_str());
  restored.run(kSteps);
  ASSERT_GT(whole.cracks().size(), 0u) << "the scene must break bonds to test the crack log";
  ASSERT_GT(whole.n_rebuilds(), 2) << "the scene must rebuild its lists";
  expect_same(whole, restored);
}

TEST(Checkpoint, DamagedStateIsRefusedAndLeavesTheSimulationAsItWas) {
  Simulation src;
  breaking_scene(src);
  src.run(100);
  io::FileContents c;
  src.save_state(c, "engine/");
  Simulation dst;
  breaking_scene(dst);
  const Real x0 = dst.particles().pos(0, 0);
  const auto n0 = dst.particles().size();

  io::FileContents missing = c;
  missing.datasets.erase("engine/bonds/fn");
  EXPECT_THROW(dst.load_state(missing, "engine/"), InputError);

  io::FileContents bad_index = c;
  bad_index.datasets["engine/contacts/j"].i64[0] = 1000000;
  try {
    dst.load_state(bad_index, "engine/");
    FAIL() << "an out-of-range contact row was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts/j"), std::string::npos) << e.what();
  }

  io::FileContents bad_shape = c;
  bad_shape.datasets["engine/particles/velocities"].shape = {5, 2};
  bad_shape.datasets["engine/particles/velocities"].f64.resize(10);
  EXPECT_THROW(dst.load_state(bad_shape, "engine/"), InputError);

  io::FileContents bad_tag = c;
  bad_tag.datasets["engine/particles/next_tag"].i64[0] += 5;  // next tag beyond the rtag table
  EXPECT_THROW(dst.load_state(bad_tag, "engine/"), InputError);

  io::FileContents bad_model = c;
  bad_model.datasets["engine/model/damping"].f64[0] = 1.5;  // damping outside [0, 1)
  EXPECT_THROW(dst.load_state(bad_model, "engine/"), InputError);

  EXPECT_EQ(dst.particles().size(), n0);
  EXPECT_EQ(dst.particles().pos(0, 0), x0);
}

}  // namespace
}  // namespace gbm
