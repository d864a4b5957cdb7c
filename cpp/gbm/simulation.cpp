#include "gbm/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gbm/core/errors.hpp"
#include "gbm/models/linear.hpp"
#include "gbm/simulation_detail.hpp"

#ifdef GBM_HAVE_OPENMP
#include <omp.h>
#endif

namespace gbm {

using detail::kChunk;
using detail::n_chunks;
using detail::sum_in_order;

namespace {
// A fixed timestep above this multiple of the limit stops the run. The bound is a lower bound
// of the critical timestep, but how much lower depends on the contacts: the fuzz test found a
// deep-overlap corner where 1.41 × the bound grew the energy by 10^20 every 20 steps. So any
// excess stops the run (the state of the last good step kept) rather than risk garbage.
constexpr Real kHardTimestepRatio = 1.0;

inline Real damped(Real f, Real v, Real alpha) {
  // local damping: F·(1 − α·sign(F·v)), sign(0) = 0. Branch-free: while a specimen cracks the
  // sign of F·v is random and a branch mispredicts (integrate was 24 % of a UCS step, 12 % of
  // an elastic one); the products are the same as the branches' (1 − α·1 = 1 − α exactly)
  const Real fv = f * v;
  const Real sign = static_cast<Real>((fv > 0.0) - (fv < 0.0));
  return f * (1.0 - alpha * sign);
}
}  // namespace

// ---------------------------------------------------------------- mutators with validation

Tag Simulation::add_discs(const Vec2Array& positions, const RealArray& radii,
                          const RealArray& densities) {
  const Tag first = particles.add_discs(positions, radii, densities, model.thickness);
  invalidate_lists();
  return first;
}

int Simulation::add_wall(const Vec2& point, const Vec2& normal, const Vec2& velocity, Real fric) {
  require_finite("wall point x", point.x());
  require_finite("wall point y", point.y());
  require_finite("wall velocity x", velocity.x());
  require_finite("wall velocity y", velocity.y());
  require_non_negative("wall fric", fric);
  Vec2 unit;
  if (!unit_direction(normal, unit))
    fail_input("wall normal = (", normal.x(), ", ", normal.y(),
               ") is not allowed: it must be a finite, non-zero vector");
  if (walls.size() >= 65535) fail_input("too many walls: at most 65535");
  Wall w;
  w.point = point;
  w.normal = unit;
  w.velocity = velocity;
  w.fric = fric;
  walls.push_back(w);
  invalidate_lists();
  return static_cast<int>(walls.size()) - 1;
}

void Simulation::clear_walls() {
  walls.clear();
  invalidate_lists();
}

Real Simulation::force_ratio() const {
  const ParticleState& P = particles;
  Real unbalanced = 0.0;
  Index n_free = 0;
  for (Index k = 0; k < P.size(); ++k) {
    if ((P.fixity[k] & (kFixVx | kFixVy)) == (kFixVx | kFixVy)) continue;
    unbalanced += std::hypot(P.force(k, 0), P.force(k, 1));
    ++n_free;
  }
  Real load = 0.0;
  Index n_load = 0;
  const auto add = [&load, &n_load](Real fx, Real fy) {
    const Real f = std::hypot(fx, fy);
    if (f > 0.0) {
      load += f;
      ++n_load;
    }
  };
  for (Index c = 0; c < contacts_.size(); ++c) add(contacts_.fx[c], contacts_.fy[c]);
  for (Index b = 0; b < bonds_.size(); ++b) add(bonds_.fx[b], bonds_.fy[b]);
  for (Index q = 0; q < joints_.size(); ++q) add(joints_.fx[q], joints_.fy[q]);
  for (Index c = 0; c < wall_contacts_.size(); ++c) add(wall_contacts_.fx[c], wall_contacts_.fy[c]);
  if (n_free == 0 || n_load == 0) return 0.0;
  return (unbalanced / n_free) / (load / n_load);
}

void Simulation::set_linear(const LinearParams& p) {
  if (p.deformability) {
    require_positive("emod", p.emod);
    require_positive("kratio", p.kratio);
  } else {
    require_positive("kn", p.kn);
    require_non_negative("ks", p.ks);
  }
  require_non_negative("fric", p.fric);
  model.linear = p;
  invalidate_lists();
}

void Simulation::set_damping(Real alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    fail_input("damping = ", alpha, " is not allowed: local damping must lie in [0, 1)");
  model.damping = alpha;
}

void Simulation::set_gravity(const Vec2& g) {
  require_finite("gravity x", g.x());
  require_finite("gravity y", g.y());
  model.gravity = g;
  invalidate_forces();
}

void Simulation::set_thickness(Real t) {
  require_positive("thickness", t);
  ParticleState::check_masses(particles.radius, particles.density, t);
  model.thickness = t;
  particles.update_mass(t);
  invalidate_lists();
}

void Simulation::set_skin(Real s) {
  require_non_negative("skin", s);
  model.skin = s;
  invalidate_lists();
}

void Simulation::set_safety(Real s) {
  if (!(s > 0.0 && s <= 1.0))
    fail_input("safety = ", s, " is not allowed: the timestep safety factor must lie in (0, 1]");
  model.safety = s;
  invalidate_lists();
}

void Simulation::set_num_threads(int n) {
  if (n < 1) fail_input("threads = ", n, " is not allowed: it must be >= 1");
  threads_ = n;
}

void Simulation::check_linear_params() const {
  const LinearParams& p = model.linear;
  const bool ok = p.deformability ? (p.emod > 0.0 && p.kratio > 0.0) : (p.kn > 0.0);
  if (!ok)
    fail_input("the linear contact model is not set: give kn (> 0) and ks, or emod and kratio");
}

Real Simulation::skin() const {
  if (model.skin > 0.0) return model.skin;
  return particles.size() > 0 ? 0.2 * particles.radius.minCoeff() : 0.0;
}

// ---------------------------------------------------------------- timestep

Real Simulation::stability_limit() {
  prepare();
  return dt_limit_;
}

Real Simulation::timestep() {
  prepare();
  return dt_;
}

void Simulation::set_timestep(Real dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    fail_input("timestep = ", dt, " s is not allowed: it must be finite and >= 0 (0 = automatic)");
  model.timestep = 0.0;
  invalidate_lists();
  if (dt > 0.0 && particles.size() > 0) {
    prepare();
    if (dt > dt_limit_)
      fail_input("timestep = ", dt, " s is not allowed: it is above the stability limit ",
                 dt_limit_,
                 " s of the current contacts; use a value <= the limit, or 0 for the "
                 "automatic timestep (",
                 model.safety, " x limit = ", model.safety * dt_limit_, " s)");
  }
  model.timestep = dt;
  if (dt > 0.0) dt_ = dt;
  dt_prev_ = 0.0;  // a new timestep: the velocities count as taken at t − Δt/2
}

Real Simulation::nominal_limit() const {
  // One contact with an identical disc (or a wall): used while nothing is within contact range.
  Real lim = std::numeric_limits<Real>::infinity();
  for (Index k = 0; k < particles.size(); ++k) {
    const Real r = particles.radius[k];
    Real kn, ks, knw, ksw;
    linear_pair_stiffness(model.linear, model.thickness, r, r, kn, ks);
    linear_wall_stiffness(model.linear, model.thickness, knw, ksw);
    const Real kmax = std::max({2.0 * kn, (4.0 + 2.0 * std::sqrt(2.0)) * ks, knw, 4.0 * ksw});
    if (kmax > 0.0) lim = std::min(lim, 2.0 / std::sqrt(kmax / particles.mass[k]));
  }
  return lim;
}

// ---------------------------------------------------------------- neighbour lists

Real Simulation::max_displacement_since_build() const {
  Real m2 = 0.0;
  const Index n = particles.size();
  if (pos_at_build_.rows() != n) return std::numeric_limits<Real>::infinity();
  for (Index k = 0; k < n; ++k)
    m2 = std::max(m2, (particles.pos.row(k) - pos_at_build_.row(k)).squaredNorm());
  return std::sqrt(m2);
}

void Simulation::prepare() {
  if (particles.size() > 0) check_linear_params();
  if (!lists_valid_) {
    rebuild();
  } else {
    Real wall_move = 0.0;
    for (const Wall& w : walls) wall_move = std::max(wall_move, w.moved.norm());
    if (max_displacement_since_build() + wall_move > 0.5 * skin()) rebuild();
  }
  if (!forces_valid_) compute_forces(0.0);
}

void Simulation::refresh() { prepare(); }

namespace {
// Spread the low 32 bits of v to the even bits of a 64-bit word (Morton interleave).
inline std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}
}  // namespace

void Simulation::sort_spatially() {
  ParticleState& P = particles;
  const Index n = P.size();
  if (n < 2) return;
  const Real x0 = P.pos.col(0).minCoeff(), y0 = P.pos.col(1).minCoeff();
  const Real extent = std::max(P.pos.col(0).maxCoeff() - x0, P.pos.col(1).maxCoeff() - y0);
  if (!std::isfinite(extent)) return;  // coordinates near ±1e308: no meaningful order
  // cells of one largest diameter, but never more than 2^31 per side
  const Real cell = std::max(2.0 * P.radius.maxCoeff(), extent / 2147483647.0);
  std::vector<std::pair<std::uint64_t, Tag>> code(static_cast<std::size_t>(n));
  for (Index r = 0; r < n; ++r) {
    const auto ix =
        static_cast<std::uint64_t>(std::min<Real>(4294967295.0, (P.pos(r, 0) - x0) / cell));
    const auto iy =
        static_cast<std::uint64_t>(std::min<Real>(4294967295.0, (P.pos(r, 1) - y0) / cell));
    code[r] = {spread_bits(ix) | (spread_bits(iy) << 1), P.tag[r]};
  }
  std::vector<Index> order(static_cast<std::size_t>(n));
  for (Index r = 0; r < n; ++r) order[r] = r;
  // ties (same cell) in tag order: the result depends on positions and tags only
  std::sort(order.begin(), order.end(), [&code](Index a, Index b) { return code[a] < code[b]; });
  P.permute(order);
  invalidate_lists();  // contacts are rebuilt from tags, with their shear history
}

void Simulation::rebuild() {
  ParticleState& P = particles;
  const Index n = P.size();
  const Real s = skin();
  ++n_rebuilds_;

  // keep the shear history of loaded contacts, sorted by tag-pair key
  history_.clear();
  for (Index c = 0; c < contacts_.size(); ++c)
    if (contacts_.fs[c] != 0.0) history_.emplace_back(contacts_.key[c], contacts_.fs[c]);
  for (Index c = 0; c < wall_contacts_.size(); ++c)
    if (wall_contacts_.fs[c] != 0.0)
      history_.emplace_back(~wall_contacts_.key[c], wall_contacts_.fs[c]);  // disjoint key space
  std::sort(history_.begin(), history_.end());
  auto recall = [this](std::uint64_t key) {
    auto it = std::lower_bound(history_.begin(), history_.end(), std::make_pair(key, -HUGE_VAL));
    return (it != history_.end() && it->first == key) ? it->second : 0.0;
  };

  ContactTable& C = contacts_;
  refresh_joints(n);
  build_pairs(P.pos, P.radius, s, grid_, C.i, C.j);
  exclude_joint_pairs();  // a smooth-joint pair never also gets a linear contact
  const Index nc = static_cast<Index>(C.i.size());
  C.key.resize(nc);
  C.kn.resize(nc);
  C.ks.resize(nc);
  C.mu.assign(nc, model.linear.fric);
  C.fn.assign(nc, 0.0);
  C.fs.resize(nc);
  C.fx.assign(nc, 0.0);
  C.fy.assign(nc, 0.0);
  C.mi.assign(nc, 0.0);
  C.mj.assign(nc, 0.0);
  for (Index c = 0; c < nc; ++c) {
    const Index a = C.i[c], b = C.j[c];
    C.key[c] = pair_key(P.tag[a], P.tag[b]);
    linear_pair_stiffness(model.linear, model.thickness, P.radius[a], P.radius[b], C.kn[c],
                          C.ks[c]);
    C.fs[c] = recall(C.key[c]);
  }
  detail::build_adjacency(n, C.i, C.j, C.adj_start, C.adj, grid_.cursor);

  refresh_bonds(n);

  // disc–wall candidates
  WallContactTable& W = wall_contacts_;
  W.p.clear();
  W.w.clear();
  for (int w = 0; w < static_cast<int>(walls.size()); ++w) {
    const Wall& wl = walls[w];
    for (Index k = 0; k < n; ++k) {
      const Real d = (P.pos.row(k).transpose() - wl.point).dot(wl.normal);
      if (d < P.radius[k] + s) {
        W.p.push_back(k);
        W.w.push_back(w);
      }
    }
  }
  const Index nw = W.size();
  W.key.resize(nw);
  W.kn.resize(nw);
  W.ks.resize(nw);
  W.mu.resize(nw);
  W.fn.assign(nw, 0.0);
  W.fs.resize(nw);
  W.fx.assign(nw, 0.0);
  W.fy.assign(nw, 0.0);
  W.m.assign(nw, 0.0);
  for (Index c = 0; c < nw; ++c) {
    W.key[c] =
        (static_cast<std::uint64_t>(P.tag[W.p[c]]) << 16) | static_cast<std::uint64_t>(W.w[c]);
    linear_wall_stiffness(model.linear, model.thickness, W.kn[c], W.ks[c]);
    W.mu[c] = walls[W.w[c]].fric;
    W.fs[c] = recall(~W.key[c]);
  }

  pos_at_build_ = P.pos;
  max_disp_ = 0.0;
  for (Wall& w : walls) w.moved.setZero();

  // stability limit over every spring that can act before the next rebuild
  bound_.reset(P);
  for (Index c = 0; c < nc; ++c) {
    const Index a = C.i[c], b = C.j[c];
    Vec2 d = (P.pos.row(b) - P.pos.row(a)).transpose();
    const Real len = d.norm();
    const Vec2 nrm = len > 0.0 ? Vec2(d / len) : Vec2(1.0, 0.0);
    bound_.add_pair(a, b, nrm, C.kn[c], C.ks[c], 0.0, P.radius[a], P.radius[b]);
  }
  for (Index c = 0; c < nw; ++c)
    bound_.add_wall(W.p[c], walls[W.w[c]].normal, W.kn[c], W.ks[c], P.radius[W.p[c]]);
  const BondTable& B = bonds_;
  for (Index b = 0; b < B.size(); ++b) {
    const Index a = B.i[b], c = B.j[b];
    Vec2 d = (P.pos.row(c) - P.pos.row(a)).transpose();
    const Real len = d.norm();
    const Vec2 nrm = len > 0.0 ? Vec2(d / len) : Vec2(1.0, 0.0);
    const BondParams& p = B.params[b];
    const BondSection& sec = B.section[b];
    bound_.add_pair(a, c, nrm, p.kn * sec.area, p.ks * sec.area, p.kn * sec.inertia, P.radius[a],
                    P.radius[c]);
  }
  const JointTable& J = joints_;
  for (Index q = 0; q < J.size(); ++q) {
    // the joint springs act along n̂_j and ŝ at the contact point, with lever arms r × e
    const Index a = J.i[q], c = J.j[q];
    const Vec2 d = (P.pos.row(c) - P.pos.row(a)).transpose();
    const Real len = d.norm();
    const Vec2 u = len > 0.0 ? Vec2(d / len) : Vec2(1.0, 0.0);
    const Vec2 ri = u * (P.radius[a] + 0.5 * (len - P.radius[a] - P.radius[c]));
    const Vec2 rj = ri - d;
    const Vec2 nj(J.nx[q], J.ny[q]), sj(-J.ny[q], J.nx[q]);
    const auto cross = [](const Vec2& r, const Vec2& e) { return r.x() * e.y() - r.y() * e.x(); };
    const Real area = J.area[q];
    bound_.add_spring(a, c, nj, J.params[q].kn * area, cross(ri, nj), cross(rj, nj));
    bound_.add_spring(a, c, sj, J.params[q].ks * area, cross(ri, sj), cross(rj, sj));
  }
  dt_limit_ = bound_.limit();

  lists_valid_ = true;
  if (model.timestep > 0.0) {
    // A fixed timestep was checked when it was set. The bound moves with the contacts: an
    // excess is counted (timestep_flags) and stops the run.
    const Real ratio = model.timestep / dt_limit_;
    if (ratio > 1.0) {
      ++timestep_exceedances_;
      max_timestep_ratio_ = std::max(max_timestep_ratio_, ratio);
    }
    if (ratio > kHardTimestepRatio) {
      const Real asked = model.timestep;
      model.timestep = 0.0;  // fall back to automatic so the simulation stays usable
      dt_ = std::isfinite(dt_limit_) ? model.safety * dt_limit_ : model.safety * nominal_limit();
      dt_prev_ = 0.0;
      throw SimulationError(concat("timestep = ", asked, " s is ", ratio, " x the stability limit ",
                                   dt_limit_, " s (at step ", step_,
                                   "): use a timestep <= the limit, or 0 for automatic (",
                                   model.safety, " x limit)"));
    }
    dt_ = model.timestep;
  } else {
    dt_ = std::isfinite(dt_limit_) ? model.safety * dt_limit_ : model.safety * nominal_limit();
    if (!std::isfinite(dt_)) dt_ = 0.0;  // no particles
  }
}

// ---------------------------------------------------------------- forces

void Simulation::compute_forces(Real dt) {
  ParticleState& P = particles;
  ContactTable& C = contacts_;
  const Index nc = C.size();
  const Index n = P.size();
  const bool track = model.track_energy;
  const Index nchunk = n_chunks(nc);
  chunk_a_.assign(static_cast<std::size_t>(nchunk), 0.0);  // strain energy
  chunk_b_.assign(static_cast<std::size_t>(nchunk), 0.0);  // friction dissipation
  const Real* px = P.pos.data();
  const Real* pv = P.vel.data();
  const Real* pw = P.spin.data();
  const Real* pr = P.radius.data();

#pragma omp parallel for schedule(static) num_threads(threads_) if (nchunk > 1)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real strain = 0.0, friction = 0.0;
    const Index c1 = std::min(nc, (ch + 1) * kChunk);
    for (Index c = ch * kChunk; c < c1; ++c) {
      const Index a = C.i[c], b = C.j[c];
      const Real dx = px[2 * b] - px[2 * a], dy = px[2 * b + 1] - px[2 * a + 1];
      const Real sum_r = pr[a] + pr[b];
      const Real d2 = dx * dx + dy * dy;
      if (!(d2 < sum_r * sum_r)) {
        if (track && C.fs[c] != 0.0) friction += 0.5 * C.fs[c] * C.fs[c] / C.ks[c];
        C.fn[c] = C.fs[c] = C.fx[c] = C.fy[c] = C.mi[c] = C.mj[c] = 0.0;
        continue;
      }
      const Real d = std::sqrt(d2);
      const Real inv_d = d > 0.0 ? 1.0 / d : 0.0;  // one division, not two
      const Real nx = d > 0.0 ? dx * inv_d : 1.0, ny = dy * inv_d;
      const Real overlap = sum_r - d;
      const Real ai = pr[a] - 0.5 * overlap, aj = pr[b] - 0.5 * overlap;
      // relative velocity of j w.r.t. i at the contact point, along t̂ = (−ny, nx)
      const Real vt = (pv[2 * b] - pv[2 * a]) * (-ny) + (pv[2 * b + 1] - pv[2 * a + 1]) * nx -
                      pw[b] * aj - pw[a] * ai;
      const LinearUpdate u =
          LinearEvaluator::update(overlap, vt * dt, C.fs[c], C.kn[c], C.ks[c], C.mu[c]);
      C.fn[c] = u.fn;
      C.fs[c] = u.fs;
      C.fx[c] = u.fn * nx - u.fs * ny;
      C.fy[c] = u.fn * ny + u.fs * nx;
      C.mi[c] = -ai * u.fs;
      C.mj[c] = -aj * u.fs;
      if (track) {
        strain += LinearEvaluator::energy(u.fn, u.fs, C.kn[c], C.ks[c]);
        friction += u.dissipated;
      }
    }
    chunk_a_[ch] = strain;
    chunk_b_[ch] = friction;
  }

  Real bond_strain = 0.0, bond_broken = 0.0;
  const Index bonds_failed = compute_bond_forces(dt, track, bond_strain, bond_broken);
  Real joint_strain = 0.0, joint_slip = 0.0, joint_broken = 0.0;
  const Index joints_failed =
      joints_.size() > 0 ? compute_joint_forces(dt, track, joint_strain, joint_slip, joint_broken)
                         : 0;

  // gather: each particle sums its contacts, then its bonds, then its joints, each in ascending
  // order (deterministic)
  const Real gx = model.gravity.x(), gy = model.gravity.y();
  Real* pf = P.force.data();
  Real* pm = P.moment.data();
  const Index* adj = C.adj.data();
  const Index* start = C.adj_start.data();
  const Real* fx = C.fx.data();
  const Real* fy = C.fy.data();
  const Real* mi = C.mi.data();
  const Real* mj = C.mj.data();
  const Index* badj = bonds_.adj.data();
  const Index* bstart = bonds_.adj_start.data();
  const Real* bfx = bonds_.fx.data();
  const Real* bfy = bonds_.fy.data();
  const Real* bmi = bonds_.mi.data();
  const Real* bmj = bonds_.mj.data();
  const Index* jadj = joints_.adj.data();
  const Index* jstart = joints_.adj_start.data();
  const Real* jfx = joints_.fx.data();
  const Real* jfy = joints_.fy.data();
  const Real* jmi = joints_.mi.data();
  const Real* jmj = joints_.mj.data();
  Index bad = -1;  // a particle with a non-finite resultant (the largest row, any will do)
#pragma omp parallel for schedule(static) num_threads(threads_) if (n > 4096) reduction(max : bad)
  for (Index k = 0; k < n; ++k) {
    Real sx = P.mass[k] * gx, sy = P.mass[k] * gy, sm = 0.0;
    // branch-free: the side bit picks the sign of the force and which moment applies (a
    // data-dependent branch here mispredicts about every other entry)
    const auto add = [&sx, &sy, &sm](const Index* adjacency, Index e0, Index e1, const Real* fx_,
                                     const Real* fy_, const Real* mi_, const Real* mj_) {
      for (Index e = e0; e < e1; ++e) {
        const Index v = adjacency[e];
        const Index c = v >> 1;
        const Real sign = static_cast<Real>(2 * (v & 1) - 1);  // +1 on j, −1 on i (exact)
        const Real* m = (v & 1) ? mj_ : mi_;
        sx += sign * fx_[c];
        sy += sign * fy_[c];
        sm += m[c];
      }
    };
    add(adj, start[k], start[k + 1], fx, fy, mi, mj);
    add(badj, bstart[k], bstart[k + 1], bfx, bfy, bmi, bmj);
    add(jadj, jstart[k], jstart[k + 1], jfx, jfy, jmi, jmj);
    pf[2 * k] = sx;
    pf[2 * k + 1] = sy;
    pm[k] = sm;
    if (!std::isfinite(sx + sy + sm)) bad = std::max(bad, k);
  }

  // walls: few contacts, serial and in table order
  WallContactTable& W = wall_contacts_;
  Real wall_strain = 0.0, wall_friction = 0.0;
  for (Wall& w : walls) {
    w.force.setZero();
    w.contact_stiffness = 0.0;
    w.n_active = 0;
  }
  for (Index c = 0; c < W.size(); ++c) {
    const Index k = W.p[c];
    Wall& wl = walls[W.w[c]];
    const Real d =
        (px[2 * k] - wl.point.x()) * wl.normal.x() + (px[2 * k + 1] - wl.point.y()) * wl.normal.y();
    const Real overlap = pr[k] - d;
    if (!(overlap > 0.0)) {
      if (track && W.fs[c] != 0.0 && W.ks[c] > 0.0)
        wall_friction += 0.5 * W.fs[c] * W.fs[c] / W.ks[c];
      W.fn[c] = W.fs[c] = W.fx[c] = W.fy[c] = W.m[c] = 0.0;
      continue;
    }
    const Real nx = -wl.normal.x(), ny = -wl.normal.y();  // particle → wall
    const Real a = pr[k] - 0.5 * overlap;
    const Real vt =
        (wl.velocity.x() - pv[2 * k]) * (-ny) + (wl.velocity.y() - pv[2 * k + 1]) * nx - pw[k] * a;
    const LinearUpdate u =
        LinearEvaluator::update(overlap, vt * dt, W.fs[c], W.kn[c], W.ks[c], W.mu[c]);
    W.fn[c] = u.fn;
    W.fs[c] = u.fs;
    const Real wx = u.fn * nx - u.fs * ny, wy = u.fn * ny + u.fs * nx;  // on the wall
    W.fx[c] = -wx;
    W.fy[c] = -wy;
    W.m[c] = -a * u.fs;
    pf[2 * k] += W.fx[c];
    pf[2 * k + 1] += W.fy[c];
    pm[k] += W.m[c];
    wl.force += Vec2(wx, wy);
    wl.contact_stiffness += W.kn[c];
    ++wl.n_active;
    if (track) {
      wall_strain += LinearEvaluator::energy(u.fn, u.fs, W.kn[c], W.ks[c]);
      wall_friction += u.dissipated;
    }
  }

  if (track) {
    strain_pending_ = sum_in_order(chunk_a_, nchunk) + wall_strain;
    energy_.dissipated_friction += sum_in_order(chunk_b_, nchunk) + wall_friction + joint_slip;
    strain_bond_pending_ = bond_strain;
    strain_joint_pending_ = joint_strain;
  }
  // always: a failure is rare and never repeated
  energy_.dissipated_bond += bond_broken + joint_broken;
  if (bonds_failed > 0) log_fresh_breaks();
  if (joints_failed > 0) log_fresh_joint_breaks();

  // a non-finite force stops the run before it can reach the positions (walls add to the
  // resultant after the gather: their few particles are checked here)
  for (Index c = 0; c < W.size(); ++c) {
    const Index k = W.p[c];
    if (!std::isfinite(pf[2 * k] + pf[2 * k + 1] + pm[k])) bad = std::max(bad, k);
  }
  if (bad >= 0) {
    const Index k = bad;
    forces_valid_ = false;
    throw SimulationError(concat("non-finite force on particle tag ", P.tag[k], " (row ", k,
                                 ") at step ", step_, ": force = (", pf[2 * k], ", ", pf[2 * k + 1],
                                 "), moment = ", pm[k]));
  }
  forces_valid_ = true;
}

// ---------------------------------------------------------------- integration

void Simulation::integrate(Real dt) {
  ParticleState& P = particles;
  // velocities live at t − Δt_prev/2: with a changed Δt, the kick to t + Δt/2 spans the mean
  // of the two half-steps (second order for a variable step; a plain Δt kick heats the system)
  const Real kick = dt_prev_ > 0.0 ? 0.5 * (dt_prev_ + dt) : dt;
  dt_prev_ = dt;
  const Index n = P.size();
  const Real alpha = model.damping;
  const bool track = model.track_energy;
  const Real gx = model.gravity.x(), gy = model.gravity.y();
  const Index nchunk = n_chunks(n);
  chunk_a_.assign(static_cast<std::size_t>(nchunk), 0.0);  // kinetic energy (centred)
  chunk_b_.assign(static_cast<std::size_t>(nchunk), 0.0);  // damping dissipation
  chunk_c_.assign(static_cast<std::size_t>(nchunk), 0.0);  // gravity work
  chunk_d_.assign(static_cast<std::size_t>(nchunk), 0.0);  // prescribed-velocity work
  Real* x = P.pos.data();
  Real* v = P.vel.data();
  Real* w = P.spin.data();
  Real* th = P.rot.data();
  const Real* f = P.force.data();
  const Real* mo = P.moment.data();
  const Real* xb = pos_at_build_.data();
  Real max_d2 = 0.0;
  Index bad = -1;

#pragma omp parallel for schedule(static) num_threads(threads_) if (nchunk > 1) \
    reduction(max                                                               \
              : max_d2, bad)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real ke = 0.0, damp = 0.0, grav = 0.0, fixw = 0.0;
    const Index k1 = std::min(n, (ch + 1) * kChunk);
    for (Index k = ch * kChunk; k < k1; ++k) {
      const Real m = P.mass[k], inv_m = 1.0 / m;
      const std::uint8_t fix = P.fixity[k];
      const Real g[2] = {m * gx, m * gy};
      for (int a = 0; a < 2; ++a) {
        const Real v0 = v[2 * k + a];
        const Real fa = f[2 * k + a];
        if (fix & (a == 0 ? kFixVx : kFixVy)) {
          if (track) {
            fixw -= (fa - g[a]) * v0 * kick;
            ke += 0.5 * m * v0 * v0;
          }
        } else {
          const Real fd = damped(fa, v0, alpha);
          const Real v1 = v0 + fd * inv_m * kick;
          v[2 * k + a] = v1;
          if (track) {
            const Real vc = 0.5 * (v0 + v1);
            ke += 0.5 * m * vc * vc;
            damp += (fa - fd) * vc * kick;
            grav += g[a] * vc * kick;
          }
        }
        x[2 * k + a] += v[2 * k + a] * dt;
      }
      {
        const Real I = P.inertia[k];
        const Real w0 = w[k];
        if (fix & kFixSpin) {
          if (track) {
            fixw -= mo[k] * w0 * kick;
            ke += 0.5 * I * w0 * w0;
          }
        } else {
          const Real md = damped(mo[k], w0, alpha);
          const Real w1 = w0 + md / I * kick;
          w[k] = w1;
          if (track) {
            const Real wc = 0.5 * (w0 + w1);
            ke += 0.5 * I * wc * wc;
            damp += (mo[k] - md) * wc * kick;
          }
        }
        th[k] += w[k] * dt;
      }
      const Real ddx = x[2 * k] - xb[2 * k], ddy = x[2 * k + 1] - xb[2 * k + 1];
      max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
      if (!std::isfinite(x[2 * k] + x[2 * k + 1] + v[2 * k] + v[2 * k + 1] + w[k] + th[k]))
        bad = std::max(bad, k);
    }
    chunk_a_[ch] = ke;
    chunk_b_[ch] = damp;
    chunk_c_[ch] = grav;
    chunk_d_[ch] = fixw;
  }
  if (bad >= 0)
    throw SimulationError(concat("non-finite position or velocity of particle tag ", P.tag[bad],
                                 " (row ", bad, ") at step ", step_));
  max_disp_ = std::sqrt(max_d2);

  if (track) {
    energy_.kinetic = sum_in_order(chunk_a_, nchunk);
    energy_.strain = strain_pending_;
    energy_.strain_bond = strain_bond_pending_;
    energy_.strain_joint = strain_joint_pending_;
    energy_.dissipated_damping += sum_in_order(chunk_b_, nchunk);
    energy_.work_body += sum_in_order(chunk_c_, nchunk);
    energy_.work_boundary += sum_in_order(chunk_d_, nchunk);
    // walls move during this step's drift with the forces of time t
    for (const Wall& wl : walls) energy_.work_boundary -= wl.force.dot(wl.velocity) * dt;
  }
  for (Wall& wl : walls) {
    wl.point += wl.velocity * dt;
    wl.moved += wl.velocity * dt;
  }
}

void Simulation::update_servos(Real dt) {
  for (Wall& wl : walls) {
    if (!wl.servo) continue;
    const Real push = -wl.force.dot(wl.normal);
    const Real error = wl.servo_force - push;  // > 0: push harder, move towards the particles
    Real vn = wl.contact_stiffness > 0.0 ? wl.servo_gain * error / (wl.contact_stiffness * dt)
                                         : std::copysign(wl.servo_vmax, error);
    vn = std::clamp(vn, -wl.servo_vmax, wl.servo_vmax);
    const Vec2 tangential = wl.velocity - wl.velocity.dot(wl.normal) * wl.normal;
    wl.velocity = tangential + vn * wl.normal;
  }
}

// ---------------------------------------------------------------- run

void Simulation::run(std::int64_t n_steps) {
  if (n_steps < 0) fail_input("n_steps = ", n_steps, " is not allowed: it must be >= 0");
  if (particles.size() == 0) fail_input("the simulation has no particles: add discs first");
  prepare();
  if (!(dt_ > 0.0) || !std::isfinite(dt_))
    throw SimulationError(concat("the timestep is ", dt_,
                                 " s: the masses or stiffnesses are out of the range double "
                                 "precision resolves (check thickness, density and radii)"));
  const bool servos =
      std::any_of(walls.begin(), walls.end(), [](const Wall& w) { return w.servo; });
  for (std::int64_t s = 0; s < n_steps; ++s) {
    if (servos) update_servos(dt_);  // from the wall forces of time t, before the walls move
    integrate(dt_);
    ++step_;
    time_ += dt_;
    Real wall_move = 0.0;
    for (const Wall& w : walls) wall_move = std::max(wall_move, w.moved.norm());
    const Real dt_used = dt_;
    if (max_disp_ + wall_move > 0.5 * skin()) {
      rebuild();
      if (!(dt_ > 0.0) || !std::isfinite(dt_))
        throw SimulationError(concat("the timestep became ", dt_, " s at step ", step_,
                                     ": the stiffness bound over/underflowed"));
    }
    compute_forces(dt_used);
  }
}

}  // namespace gbm
