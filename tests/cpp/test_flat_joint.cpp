// Flat-joint evaluator against closed forms (docs/theory.md, "Flat joint"): the element
// integrals over a partly open element (PFC eq. 33–36), the interface's bending stiffness for
// any element count, tension and shear breaks, partial breakage in bending, friction, energy.
#include <gtest/gtest.h>

#include <cmath>

#include "gbm/models/flat_joint.hpp"

using namespace gbm;

namespace {
constexpr Real kT = 1.0;     // m, thickness
constexpr Real kR = 1e-3;    // m, R̄
constexpr Real kKn = 1e12;   // Pa/m
constexpr Real kKs = 4e11;   // Pa/m
constexpr Real kTen = 10e6;  // Pa
constexpr Real kCoh = 20e6;  // Pa

FlatJointParams params() {
  FlatJointParams p;
  p.kn = kKn;
  p.ks = kKs;
  p.ten = kTen;
  p.coh = kCoh;
  p.tan_fa = std::tan(30.0 * M_PI / 180.0);
  p.fric = 0.5;
  return p;
}

FlatJointGeometry geometry(int n) {
  FlatJointGeometry g;
  g.n = n;
  g.radius = kR;
  return g;
}

FlatJointVars bonded(int n) {
  FlatJointVars v;
  for (int e = 0; e < n; ++e) v.state[e] = kFlatBonded;
  return v;
}
}  // namespace

// PFC's four cases of an unbonded element with end gaps ga (s = +r̄) and gb (s = −r̄).
TEST(FlatJoint, ElementIntegralsMatchThePartialContactFormulas) {
  const Real half = 0.25e-3, knt = kKn * kT;
  const struct {
    Real gc, theta;
  } cases[] = {{-1e-7, 2e-4}, {-1e-7, -2e-4}, {3e-8, 5e-4}, {3e-8, -5e-4}, {-2e-7, 1e-5}};
  for (const auto& c : cases) {
    const Real ga = c.gc - half * c.theta, gb = c.gc + half * c.theta;
    Real fn_expect, m_expect;  // tension +; moment about the centroid, +s toward ga
    if (ga <= 0.0 && gb <= 0.0) {
      fn_expect = knt * half * (ga + gb);
      m_expect = knt * half * half * (ga - gb) / 3.0;
    } else if (ga < 0.0 && gb > 0.0) {
      fn_expect = knt * half * ga * ga / (ga - gb);
      m_expect = knt * half * half * ga * ga * (ga - 3.0 * gb) / (3.0 * (gb - ga) * (gb - ga));
      // PFC's M_b = −∫(ζ − r̄)σ dA measures ζ from the ga end; ours is ∫ s σ dA with s = r̄ − ζ:
      // the same number
    } else if (gb < 0.0 && ga > 0.0) {
      fn_expect = knt * half * gb * gb / (gb - ga);
      m_expect = knt * half * half *
                 (-(gb - ga) * (gb - ga) * (gb - ga) - ga * ga * (ga - 3.0 * gb)) /
                 (3.0 * (gb - ga) * (gb - ga));
    } else {
      fn_expect = m_expect = 0.0;
    }
    Real fn, m;
    FlatJointEvaluator::integrate(c.gc, c.theta, half, false, knt, fn, m);
    const Real scale = knt * half * (std::abs(ga) + std::abs(gb));
    EXPECT_NEAR(fn, fn_expect, 1e-12 * scale) << c.gc << " " << c.theta;
    EXPECT_NEAR(m, m_expect, 1e-12 * scale * half) << c.gc << " " << c.theta;
  }
}

TEST(FlatJoint, BendingStiffnessIsTheWholeInterfacesForAnyElementCount) {
  const Real theta = 1e-6, inertia = kT * std::pow(2 * kR, 3) / 12;
  for (int n = 1; n <= kMaxFlatElements; ++n) {
    FlatJointVars v = bonded(n);
    const FlatJointUpdate u =
        FlatJointEvaluator::update(0.0, 0.0, theta, v, params(), geometry(n), kT);
    EXPECT_NEAR(u.moment, -kKn * inertia * theta, 1e-12 * kKn * inertia * theta) << n;
    EXPECT_NEAR(u.fn, 0.0, 1e-9 * kKn * kT * kR * kR * theta) << n;
    EXPECT_EQ(u.broke, 0);
  }
}

TEST(FlatJoint, TensionBreaksEveryElementAtTheStrength) {
  const int n = 4;
  const Real area = 2 * kR * kT, u_break = kTen / kKn;
  FlatJointVars v = bonded(n);
  FlatJointUpdate u =
      FlatJointEvaluator::update(0.999 * u_break, 0.0, 0.0, v, params(), geometry(n), kT);
  EXPECT_EQ(u.broke, 0);
  EXPECT_NEAR(-u.fn, 0.999 * kTen * area, 1e-9 * kTen * area);
  u = FlatJointEvaluator::update(1.001 * u_break, 0.0, 0.0, v, params(), geometry(n), kT);
  EXPECT_EQ(u.broke, 0b1111);
  EXPECT_EQ(u.fn, 0.0);
  // released: the strain energy at the trial state, ½F²/(k_n A), all of it (nothing remains)
  const Real f = 1.001 * kTen * area;
  EXPECT_NEAR(u.released, 0.5 * f * f / (kKn * area), 1e-9 * u.released);
  for (int e = 0; e < n; ++e) EXPECT_EQ(v.state[e], kFlatBrokeTension);
}

TEST(FlatJoint, ShearBreakUnderCompressionThenFriction) {
  const int n = 2;
  const Real area = 2 * kR * kT, p = 5e6, closure = -p / kKn;
  const FlatJointParams q = params();
  const Real strength = area * (kCoh + p * q.tan_fa);
  FlatJointVars v = bonded(n);
  const Real step = strength / (kKs * area) / 1000;
  FlatJointUpdate u;
  int k = 0;
  for (; k < 2000 && !u.broke; ++k)
    u = FlatJointEvaluator::update(closure, step, 0.0, v, q, geometry(n), kT);
  EXPECT_EQ(u.broke, 0b11);
  EXPECT_NEAR(k, 1001, 1);  // the break comes at the 1001st increment: 1000 reach the strength
  EXPECT_EQ(u.fs, 0.0);
  EXPECT_NEAR(u.fn, p * area, 1e-9 * p * area);
  for (int s = 0; s < 1000; ++s)
    u = FlatJointEvaluator::update(closure, step, 0.0, v, q, geometry(n), kT);
  EXPECT_NEAR(u.fs, -q.fric * p * area, 1e-9 * p * area);
  EXPECT_TRUE(u.slip);
  // each sliding step dissipates μF_n times the plastic slip, the whole increment here
  EXPECT_NEAR(u.dissipated, q.fric * p * area * step, 1e-6 * q.fric * p * area * step);
}

TEST(FlatJoint, BendingBreaksOneElementThenCarriesAThird) {
  const int n = 2;
  const Real theta1 = 2 * kTen / (kKn * kR);  // outer centroid |ρ| = R̄/2 reaches σc
  FlatJointVars v = bonded(n);
  FlatJointUpdate u =
      FlatJointEvaluator::update(0.0, 0.0, 0.999 * theta1, v, params(), geometry(n), kT);
  EXPECT_EQ(u.broke, 0);
  EXPECT_NEAR(-u.moment, 0.999 * 4.0 / 3.0 * kT * kR * kR * kTen, 1e-9 * kTen * kR * kR);
  u = FlatJointEvaluator::update(0.0, 0.0, 0.002 * theta1, v, params(), geometry(n), kT);
  EXPECT_EQ(u.broke, 0b10);  // element 1, at ρ < 0: the side that opens for θ > 0
  EXPECT_EQ(v.state[0], kFlatBonded);
  const Real theta = v.rotation;
  EXPECT_NEAR(u.moment, -kKn * kT * std::pow(kR, 3) * theta / 3,
              1e-9 * kKn * std::pow(kR, 3) * theta);
  EXPECT_NEAR(u.fn, 0.5 * kKn * kT * kR * kR * theta, 1e-9 * kKn * kR * kR * theta);
}

TEST(FlatJoint, StrainEnergyOfTheWholeInterface) {
  const int n = 3;
  const Real area = 2 * kR * kT, inertia = kT * std::pow(2 * kR, 3) / 12;
  FlatJointVars v = bonded(n);
  const FlatJointUpdate u =
      FlatJointEvaluator::update(2e-6, 1e-6, 1e-4, v, params(), geometry(n), kT);
  // a linear stress over the interface: the elements' energies sum to the whole one's
  const Real expect = 0.5 * u.fn * u.fn / (kKn * area) + 0.5 * u.fs * u.fs / (kKs * area) +
                      0.5 * u.moment * u.moment / (kKn * inertia);
  EXPECT_NEAR(u.strain, expect, 1e-9 * expect);
}
