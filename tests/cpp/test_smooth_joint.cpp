// Smooth-joint evaluator against closed forms: stiffness, bond failure, Coulomb slip, dilation,
// no tension, absolute normal force after reopening, slip energy.
#include <gtest/gtest.h>

#include <cmath>

#include "gbm/models/smooth_joint.hpp"

using namespace gbm;

namespace {
constexpr Real kArea = 2e-3;  // m², A = 2·R̄·t for R̄ = 1 mm, t = 1 m

JointParams params() {
  JointParams p;
  p.kn = 2e13;
  p.ks = 1e13;
  p.fric = 0.5;
  p.tan_da = std::tan(10.0 * M_PI / 180.0);
  p.ten = 5e6;
  p.coh = 10e6;
  p.tan_fa = std::tan(30.0 * M_PI / 180.0);
  return p;
}

// Apply n equal increments, returning the last update.
JointUpdate drive(JointVars& v, Real dun, Real dus, int n, const JointParams& p) {
  JointUpdate u;
  for (int k = 0; k < n; ++k) {
    u = SmoothJointEvaluator::update(dun, dus, v, p, kArea);
    v = u.v;
    if (u.failed) break;
  }
  return u;
}
}  // namespace

TEST(SmoothJoint, BondedStiffnessPerUnitArea) {
  const auto p = params();
  JointVars v;
  const auto u = SmoothJointEvaluator::update(1e-9, 2e-9, v, p, kArea);
  EXPECT_DOUBLE_EQ(u.v.fn, p.kn * kArea * 1e-9);
  EXPECT_DOUBLE_EQ(u.v.fs, -p.ks * kArea * 2e-9);
  EXPECT_EQ(u.v.state, kJointBonded);
  EXPECT_FALSE(u.failed);
  // a bonded joint carries tension
  const auto t = SmoothJointEvaluator::update(-3e-9, 0.0, u.v, p, kArea);
  EXPECT_DOUBLE_EQ(t.v.fn, p.kn * kArea * -2e-9);
}

TEST(SmoothJoint, TensileFailureAtStrength) {
  const auto p = params();
  JointVars v;
  const Real step = 1e-12;  // m per increment: the force resolution is kn·A·step = 4e-2 N
  const auto u = drive(v, -step, 0.0, 1000000, p);
  ASSERT_TRUE(u.failed);
  EXPECT_EQ(u.v.state, kJointBrokeTension);
  const Real expected = p.ten * kArea;  // 10 kN
  EXPECT_NEAR(-u.sigma * kArea, expected, p.kn * kArea * step + 1e-9);
  EXPECT_EQ(u.v.fn, 0.0);
  EXPECT_EQ(u.v.fs, 0.0);
  EXPECT_NEAR(u.released, 0.5 * expected * expected / (p.kn * kArea), 1e-3 * u.released);
  // broken and open: pulling further gives no force
  const auto w = SmoothJointEvaluator::update(-1e-9, 0.0, u.v, p, kArea);
  EXPECT_EQ(w.v.fn, 0.0);
  EXPECT_FALSE(w.failed);
}

TEST(SmoothJoint, ShearFailureWithNormalStress) {
  const auto p = params();
  for (const Real sigma : {0.0, 4e6}) {
    JointVars v;
    if (sigma > 0.0) v = SmoothJointEvaluator::update(sigma / p.kn, 0.0, v, p, kArea).v;
    const Real step = 1e-11;  // force resolution 0.2 N against a strength of 20–25 kN
    const auto u = drive(v, 0.0, step, 1000000, p);
    ASSERT_TRUE(u.failed) << sigma;
    EXPECT_EQ(u.v.state, kJointBrokeShear);
    const Real strength = (p.coh + sigma * p.tan_fa) * kArea;
    EXPECT_NEAR(u.tau * kArea, strength, p.ks * kArea * step + 1e-6 * strength) << sigma;
    // after the break the shear force drops to the Coulomb limit
    EXPECT_NEAR(std::abs(u.v.fs), p.fric * u.v.fn, 1e-9 * strength) << sigma;
    EXPECT_GT(u.released, 0.0);
  }
}

TEST(SmoothJoint, UnbondedSlipAndDilation) {
  auto p = params();
  JointVars v;
  v.state = kJointUnbonded;
  v = SmoothJointEvaluator::update(1e-7, 0.0, v, p, kArea).v;  // F_n = 4 kN
  const Real fn0 = v.fn;
  // elastic until μF_n, then one increment that overshoots the limit
  const Real fs_limit = p.fric * fn0;
  const Real dus_el = 0.5 * fs_limit / (p.ks * kArea);
  auto u = SmoothJointEvaluator::update(0.0, dus_el, v, p, kArea);
  EXPECT_FALSE(u.slip);
  EXPECT_DOUBLE_EQ(u.v.fs, -0.5 * fs_limit);
  const Real dus = 1.5 * fs_limit / (p.ks * kArea);  // trial |F_s*| = 2 μF_n
  const auto s = SmoothJointEvaluator::update(0.0, dus, u.v, p, kArea);
  EXPECT_TRUE(s.slip);
  const Real trial = 2.0 * fs_limit;
  // ΔF_n = (k_n/k_s)(|F_s*| − μF_n) tan ψ
  EXPECT_NEAR(s.v.fn - fn0, p.kn / p.ks * (trial - fs_limit) * p.tan_da, 1e-9 * fn0);
  // the shear force sits at μ·F_n of the normal force before the dilation
  EXPECT_NEAR(s.v.fs, -fs_limit, 1e-9 * fs_limit);
  // without dilation the normal force is unchanged
  p.tan_da = 0.0;
  const auto s0 = SmoothJointEvaluator::update(0.0, dus, u.v, p, kArea);
  EXPECT_DOUBLE_EQ(s0.v.fn, fn0);
}

TEST(SmoothJoint, SteadySlidingDissipatesMuFnTimesSlip) {
  auto p = params();
  p.tan_da = 0.0;
  JointVars v;
  v.state = kJointUnbonded;
  v = SmoothJointEvaluator::update(1e-7, 0.0, v, p, kArea).v;
  const Real ds = 1e-9;
  const Real per_step = p.fric * v.fn * ds;  // F·Δs at the Coulomb limit
  int steady = 0;
  bool was_slipping = false;
  // μF_n/(k_s A) = 1e-7 m: 100 elastic increments, then sliding
  for (int k = 0; k < 400; ++k) {
    const auto u = SmoothJointEvaluator::update(0.0, ds, v, p, kArea);
    v = u.v;
    if (!u.slip) {
      EXPECT_EQ(u.dissipated, 0.0);  // elastic increments store what they receive
    }
    if (was_slipping) {
      EXPECT_NEAR(u.dissipated, per_step, 1e-9 * per_step);
      ++steady;
    }
    was_slipping = u.slip;
  }
  EXPECT_GT(steady, 290);
}

TEST(SmoothJoint, NoTensionAndAbsoluteReclosure) {
  auto p = params();
  JointVars v;
  v.state = kJointUnbonded;
  v = SmoothJointEvaluator::update(1e-7, 0.0, v, p, kArea).v;
  const Real fn0 = v.fn;
  v = SmoothJointEvaluator::update(-3e-7, 0.0, v, p, kArea).v;  // opens 2e-7 past contact
  EXPECT_EQ(v.fn, 0.0);
  v = SmoothJointEvaluator::update(1e-7, 0.0, v, p, kArea).v;  // still open by 1e-7
  EXPECT_EQ(v.fn, 0.0);
  v = SmoothJointEvaluator::update(2e-7, 0.0, v, p, kArea).v;  // back to the first position
  EXPECT_NEAR(v.fn, fn0, 1e-9 * fn0);
}
