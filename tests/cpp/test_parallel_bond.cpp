// Parallel-bond evaluator against closed forms (2D section, incremental law, strength checks).
#include <gtest/gtest.h>

#include <cmath>

#include "gbm/models/parallel_bond.hpp"

using namespace gbm;

namespace {
BondParams params() {
  BondParams p;
  p.kn = 1e12;
  p.ks = 4e11;
  p.ten = 10e6;
  p.coh = 20e6;
  p.tan_fa = std::tan(30.0 * M_PI / 180.0);
  return p;
}
}  // namespace

TEST(ParallelBond, SectionOf2DBond) {
  const auto s = BondSection::of(0.8, 1e-3, 2e-3, 1.0);
  EXPECT_DOUBLE_EQ(s.radius, 0.8e-3);
  EXPECT_DOUBLE_EQ(s.area, 2 * 0.8e-3);
  EXPECT_DOUBLE_EQ(s.inertia, 2.0 / 3.0 * std::pow(0.8e-3, 3));
}

TEST(ParallelBond, IncrementalStiffness) {
  const auto p = params();
  const auto s = BondSection::of(1.0, 1e-3, 1e-3, 1.0);
  const auto u = ParallelBondEvaluator::single(1e-7, 2e-7, 1e-5, 0, 0, 0, p, s);
  EXPECT_DOUBLE_EQ(u.fn, -p.kn * s.area * 1e-7);
  EXPECT_DOUBLE_EQ(u.fs, -p.ks * s.area * 2e-7);
  EXPECT_DOUBLE_EQ(u.m, -p.kn * s.inertia * 1e-5);
  EXPECT_EQ(u.state, kBonded);
  EXPECT_NEAR(u.energy,
              0.5 * u.fn * u.fn / (p.kn * s.area) + 0.5 * u.fs * u.fs / (p.ks * s.area) +
                  0.5 * u.m * u.m / (p.kn * s.inertia),
              1e-18);
}

TEST(ParallelBond, TensionAtStrengthAndBeforeShear) {
  const auto p = params();
  const auto s = BondSection::of(1.0, 1e-3, 1e-3, 1.0);
  const Real f_c = p.ten * s.area;  // tensile force at failure
  auto below = ParallelBondEvaluator::single(0, 0, 0, -0.999 * f_c, 0, 0, p, s);
  EXPECT_EQ(below.state, kBonded);
  auto at = ParallelBondEvaluator::single(0, 0, 0, -1.0001 * f_c, 0, 0, p, s);
  EXPECT_EQ(at.state, kBrokeTension);
  EXPECT_EQ(at.fn, 0.0);
  // both criteria exceeded: tension is reported
  auto both = ParallelBondEvaluator::single(0, 0, 0, -2 * f_c, 10 * p.coh * s.area, 0, p, s);
  EXPECT_EQ(both.state, kBrokeTension);
}

TEST(ParallelBond, ShearStrengthFollowsNormalStress) {
  const auto p = params();
  const auto s = BondSection::of(1.0, 1e-3, 1e-3, 1.0);
  const Real fn = 5e6 * s.area;  // 5 MPa compression
  const Real tau_c = p.coh + p.tan_fa * 5e6;
  EXPECT_EQ(ParallelBondEvaluator::single(0, 0, 0, fn, 0.999 * tau_c * s.area, 0, p, s).state,
            kBonded);
  const auto u = ParallelBondEvaluator::single(0, 0, 0, fn, 1.001 * tau_c * s.area, 0, p, s);
  EXPECT_EQ(u.state, kBrokeShear);
  EXPECT_NEAR(u.shear_strength, tau_c, 1e-6);
  // in tension the strength falls, but never below c̄ − tan φ̄·σ̄c
  const auto t = ParallelBondEvaluator::single(0, 0, 0, -0.5 * p.ten * s.area, 0, 0, p, s);
  EXPECT_NEAR(t.shear_strength, p.coh - p.tan_fa * 0.5 * p.ten, 1e-6);
}

TEST(ParallelBond, BendingTerm) {
  auto p = params();
  p.mcf = 0.5;
  const auto s = BondSection::of(1.0, 1e-3, 1e-3, 1.0);
  const Real m_c = p.ten * s.inertia / (p.mcf * s.radius);  // β̄|M̄|R̄/Ī = σ̄c
  EXPECT_EQ(ParallelBondEvaluator::single(0, 0, 0, 0, 0, 0.999 * m_c, p, s).state, kBonded);
  EXPECT_EQ(ParallelBondEvaluator::single(0, 0, 0, 0, 0, -1.001 * m_c, p, s).state, kBrokeTension);
}
