// Linear contact law against closed forms.
#include <gtest/gtest.h>

#include "gbm/core/model.hpp"
#include "gbm/models/linear.hpp"

using gbm::LinearEvaluator;

TEST(Linear, NormalForceIsStiffnessTimesOverlap) {
  const auto u = LinearEvaluator::single(2e-6, 0.0, 0.0, 5e8, 2e8, 0.5);
  EXPECT_DOUBLE_EQ(u.fn, 5e8 * 2e-6);
  EXPECT_DOUBLE_EQ(u.fs, 0.0);
  EXPECT_FALSE(u.slip);
}

TEST(Linear, NoTensionWhenOpen) {
  const auto u = LinearEvaluator::single(-1e-6, 1e-6, 123.0, 5e8, 2e8, 0.5);
  EXPECT_EQ(u.fn, 0.0);
  EXPECT_EQ(u.fs, 0.0);  // history is dropped once the contact opens
}

TEST(Linear, ElasticShearIsIncremental) {
  // two increments of 1e-7 m against ks = 2e8 N/m: Fs = −ks·Σ Δδs, below μFn = 500 N
  auto u = LinearEvaluator::single(2e-6, 1e-7, 0.0, 5e8, 2e8, 0.5);
  u = LinearEvaluator::single(2e-6, 1e-7, u.fs, 5e8, 2e8, 0.5);
  EXPECT_NEAR(u.fs, -2e8 * 2e-7, 1e-9);
  EXPECT_FALSE(u.slip);
  EXPECT_EQ(u.dissipated, 0.0);
}

TEST(Linear, CoulombSlipAtMuFn) {
  const double kn = 5e8, ks = 2e8, mu = 0.5, overlap = 2e-6;
  const double fn = kn * overlap;                                          // 1000 N
  const auto u = LinearEvaluator::single(overlap, 1e-5, 0.0, kn, ks, mu);  // trial −2000 N
  EXPECT_TRUE(u.slip);
  EXPECT_DOUBLE_EQ(u.fs, -mu * fn);
  // from rest: the elastic range μFn/ks is stored, the rest of the slip μFn·(Δ − μFn/ks) is lost
  // against the mean force: −Δ·(0 + fs)/2 − fs²/(2ks) with fs = −μFn
  EXPECT_NEAR(u.dissipated, 0.5 * 1e-5 * mu * fn - 0.5 * mu * mu * fn * fn / ks, 1e-12);
  // sliding on at the limit: all the work μFn·|Δ| is dissipated
  const auto v = LinearEvaluator::single(overlap, 1e-5, u.fs, kn, ks, mu);
  EXPECT_NEAR(v.dissipated, mu * fn * 1e-5, 1e-12);
  // frictionless contacts dissipate nothing
  // frictionless: no shear force at all
  EXPECT_EQ(LinearEvaluator::single(overlap, 1e-5, 0.0, kn, ks, 0.0).fs, 0.0);
  EXPECT_EQ(LinearEvaluator::single(overlap, 1e-5, 0.0, kn, ks, 0.0).dissipated, 0.0);
}

TEST(Linear, DeformabilityMethodStiffness) {
  gbm::LinearParams p;
  p.deformability = true;
  p.emod = 62e9;
  p.kratio = 2.5;
  double kn, ks;
  gbm::linear_pair_stiffness(p, 1.0, 0.3e-3, 0.5e-3, kn, ks);
  EXPECT_DOUBLE_EQ(kn, 2.0 * 0.3e-3 * 62e9 / 0.8e-3);  // A·E*/L, A = 2·min R·t, L = R1 + R2
  EXPECT_DOUBLE_EQ(ks, kn / 2.5);
  gbm::linear_wall_stiffness(p, 1.0, kn, ks);
  EXPECT_DOUBLE_EQ(kn, 2.0 * 62e9);  // A = 2Rt, L = R
}
