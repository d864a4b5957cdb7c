// The contact loop (blocks of 64, a branch-free vectorised pass) against the scalar law it
// replaces, row by row and bit for bit: LinearEvaluator::update in pair_frame's frame, and the
// energy sums added in contact order. Rows cover every branch of the scalar law: open,
// touching, pressed to exactly zero overlap, coincident centres, slipping, ks = 0, μ = 0, and
// blocks and chunks left partly filled.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "gbm/engine_state.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"
#include "gbm/models/linear.hpp"

namespace {

using gbm::Index;
using gbm::Real;

std::uint64_t bits(Real x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// The contact loop as it was before the blocks (commit 96719d2), one contact at a time, with
/// its branch on open contacts; the law itself is LinearEvaluator's (closed forms: test_linear).
struct Reference {
  std::vector<Real> fn, fs, fx, fy, mi, mj;
  Real strain = 0.0, friction = 0.0;
};

Reference scalar_loop(const gbm::State& s, Real dt, bool track) {
  const gbm::ParticleState& P = s.particles;
  const gbm::ContactTable& C = s.contacts;
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();
  Reference r;
  for (Index c = 0; c < C.size(); ++c) {
    const Index a = C.i[c], b = C.j[c];
    const Real dx = px[2 * b] - px[2 * a], dy = px[2 * b + 1] - px[2 * a + 1];
    const Real sum_r = pr[a] + pr[b];
    const Real d2 = dx * dx + dy * dy;
    if (!(d2 < sum_r * sum_r)) {
      if (track && C.fs[c] != 0.0) r.friction += 0.5 * C.fs[c] * C.fs[c] / C.ks[c];
      for (auto* col : {&r.fn, &r.fs, &r.fx, &r.fy, &r.mi, &r.mj}) col->push_back(0.0);
      continue;
    }
    const gbm::PairFrame f = gbm::pair_frame(dx, dy, std::sqrt(d2));
    const Real overlap = sum_r - f.d;
    const Real ai = pr[a] - 0.5 * overlap, aj = pr[b] - 0.5 * overlap;
    const Real vt = (pv[2 * b] - pv[2 * a]) * (-f.ny) + (pv[2 * b + 1] - pv[2 * a + 1]) * f.nx -
                    pw[b] * aj - pw[a] * ai;
    const gbm::LinearUpdate u =
        gbm::LinearEvaluator::update(overlap, vt * dt, C.fs[c], C.kn[c], C.ks[c], C.mu[c]);
    r.fn.push_back(u.fn);
    r.fs.push_back(u.fs);
    r.fx.push_back(u.fn * f.nx - u.fs * f.ny);
    r.fy.push_back(u.fn * f.ny + u.fs * f.nx);
    r.mi.push_back(-ai * u.fs);
    r.mj.push_back(-aj * u.fs);
    if (track) {
      r.strain += gbm::LinearEvaluator::energy(u.fn, u.fs, C.kn[c], C.ks[c]);
      r.friction += u.dissipated;
    }
  }
  return r;
}

/// 2,500 discs on a jittered grid of pitch 1 m (radii 0.45–0.55 m: about half the neighbour
/// pairs overlap), random velocities and spins, and every pair of centres closer than 1.6 m as
/// a contact row with a random shear history. Rows 0–2 are the special cases.
gbm::State scene(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u01(0.0, 1.0);
  const int side = 50;
  const Index n = side * side;
  gbm::Vec2Array pos(n, 2);
  gbm::RealArray rad(n), rho(n);
  for (Index k = 0; k < n; ++k) {
    pos(k, 0) = (k % side) + 0.1 * (u01(rng) - 0.5);
    pos(k, 1) = (k / side) + 0.1 * (u01(rng) - 0.5);
    rad[k] = 0.45 + 0.1 * u01(rng);
    rho[k] = 2600.0;
  }
  pos.row(1) = pos.row(0);                  // row 0: coincident centres
  pos(3, 0) = pos(2, 0) + rad[2] + rad[3];  // row 1: touching at zero overlap, to rounding
  pos(3, 1) = pos(2, 1);
  gbm::State s;
  s.particles.add_discs(pos, rad, rho, 1.0);
  for (Index k = 0; k < n; ++k) {
    s.particles.vel(k, 0) = u01(rng) - 0.5;
    s.particles.vel(k, 1) = u01(rng) - 0.5;
    s.particles.spin[k] = 2.0 * (u01(rng) - 0.5);
  }
  gbm::ContactTable& C = s.contacts;
  auto add = [&](Index a, Index b) {
    C.i.push_back(a);
    C.j.push_back(b);
    C.key.push_back(0);
    const Real pick = u01(rng);
    C.kn.push_back(1e8 * (0.5 + u01(rng)));
    C.ks.push_back(pick < 0.05 ? 0.0 : 4e7 * (0.5 + u01(rng)));  // some without shear spring
    C.mu.push_back(pick > 0.9 ? 0.0 : 0.6 * u01(rng));           // some frictionless
    // shear histories from none to past any Coulomb limit here (so some rows slip); none on
    // a row without a shear spring, as the law leaves it
    const bool none = C.ks.back() == 0.0 || u01(rng) < 0.2;
    C.fs.push_back(none ? 0.0 : 4e6 * (u01(rng) - 0.5));
  };
  add(0, 1);
  add(2, 3);
  add(4, 4 + side);
  for (Index a = 0; a < n; ++a)
    for (Index b = a + 1; b < std::min(n, a + 2 * side + 2); ++b) {
      const Real dx = pos(b, 0) - pos(a, 0), dy = pos(b, 1) - pos(a, 1);
      if (dx * dx + dy * dy < 1.6 * 1.6) add(a, b);
    }
  for (auto* col : {&C.fn, &C.fx, &C.fy, &C.mi, &C.mj}) col->assign(C.i.size(), -1.0);
  return s;
}

void expect_rows_equal(const Reference& r, const gbm::ContactTable& C) {
  ASSERT_EQ(static_cast<Index>(r.fn.size()), C.size());
  Index mismatched = 0;
  for (Index c = 0; c < C.size(); ++c)
    mismatched += bits(r.fn[c]) != bits(C.fn[c]) || bits(r.fs[c]) != bits(C.fs[c]) ||
                  bits(r.fx[c]) != bits(C.fx[c]) || bits(r.fy[c]) != bits(C.fy[c]) ||
                  bits(r.mi[c]) != bits(C.mi[c]) || bits(r.mj[c]) != bits(C.mj[c]);
  EXPECT_EQ(mismatched, 0) << "of " << C.size() << " rows";
}

}  // namespace

TEST(ContactLoop, EqualsTheScalarLawBitForBit) {
  for (const bool track : {false, true})
    for (const int threads : {1, 2}) {
      gbm::State s = scene(7);
      const Index nc = s.contacts.size();
      ASSERT_GT(nc, 3 * 1024);  // several chunks, the last and its last block partly filled
      ASSERT_NE(nc % 64, 0);
      const Real dt = 1e-4;
      const Reference r = scalar_loop(s, dt, track);
      // the scene exercises every branch of the law
      Index open = 0, slipping = 0;
      for (Index c = 0; c < nc; ++c) {
        open += r.fn[c] == 0.0;
        slipping += r.fn[c] > 0.0 && std::abs(r.fs[c]) == s.contacts.mu[c] * r.fn[c];
      }
      EXPECT_GT(open, nc / 10);
      EXPECT_GT(slipping, nc / 20);
      EXPECT_EQ(r.fn[1], 0.0);  // touching at zero overlap: no force
      gbm::Model model;
      model.track_energy = track;
      gbm::Workspace work;
      const gbm::FamilyTotals t = gbm::linear_contact_forces(model, s, work, dt, threads);
      expect_rows_equal(r, s.contacts);
      if (track) {
        // the chunks' partial sums, each in contact order, added in chunk order: another
        // association of the same non-negative terms, within (n − 1)·ε ≈ 4e-13 of one sum
        EXPECT_GT(r.strain, 0.0);
        EXPECT_GT(r.friction, 0.0);
        EXPECT_NEAR(t.strain, r.strain, 1e-12 * r.strain);
        EXPECT_NEAR(t.dissipated, r.friction, 1e-12 * r.friction);
      }
    }
}
