// Smooth joints: installation, the joint loop, row refresh at rebuild and the crack log.
#include <algorithm>
#include <cmath>

#include "gbm/core/errors.hpp"
#include "gbm/simulation.hpp"
#include "gbm/simulation_detail.hpp"

namespace gbm {

using detail::kChunk;
using detail::n_chunks;
using detail::sum_in_order;

namespace {
// Contact point on the centre line (as for bonds) and its lever arms from both centres.
struct JointGeometry {
  Real rix, riy;  ///< m, x_c − x_i
  Real rjx, rjy;  ///< m, x_c − x_j
};

inline JointGeometry joint_geometry(const Real* px, const Real* pr, Index i, Index j) {
  const Real dx = px[2 * j] - px[2 * i], dy = px[2 * j + 1] - px[2 * i + 1];
  const Real d = std::sqrt(dx * dx + dy * dy);
  const Real inv_d = d > 0.0 ? 1.0 / d : 0.0;  // one division, not two
  const Real ux = d > 0.0 ? dx * inv_d : 1.0, uy = dy * inv_d;
  const Real ci = pr[i] + 0.5 * (d - pr[i] - pr[j]);
  JointGeometry g;
  g.rix = ci * ux;
  g.riy = ci * uy;
  g.rjx = g.rix - dx;
  g.rjy = g.riy - dy;
  return g;
}
}  // namespace

void Simulation::add_smooth_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                                   const std::vector<JointParams>& params,
                                   const std::vector<Real>& rmul, const std::vector<Vec2>& normal,
                                   const std::vector<std::uint8_t>& bonded) {
  const std::size_t nj = a.size();
  if (b.size() != nj || params.size() != nj || rmul.size() != nj || normal.size() != nj ||
      bonded.size() != nj)
    fail_input("joint arrays must have the same length: tags_a ", a.size(), ", tags_b ", b.size(),
               ", parameters ", params.size(), ", sj_rmul ", rmul.size(), ", normals ",
               normal.size(), ", bonded ", bonded.size());
  std::vector<std::uint64_t> keys;
  keys.reserve(nj + static_cast<std::size_t>(joints_.size()));
  for (std::size_t k = 0; k < nj; ++k) {
    detail::require_link(particles, a[k], b[k], k, "joint");
    const JointParams& p = params[k];
    detail::require_non_negative_at("sj_kn", k, p.kn);
    detail::require_non_negative_at("sj_ks", k, p.ks);
    detail::require_non_negative_at("sj_fric", k, p.fric);
    detail::require_non_negative_at("tan(sj_da)", k, p.tan_da);
    detail::require_non_negative_at("sj_ten", k, p.ten);
    detail::require_non_negative_at("sj_coh", k, p.coh);
    detail::require_non_negative_at("tan(sj_fa)", k, p.tan_fa);
    detail::require_positive_at("sj_rmul", k, rmul[k]);
    Vec2 unit;
    if (!unit_direction(normal[k], unit))
      fail_input("joint normal[", k, "] = (", normal[k].x(), ", ", normal[k].y(),
                 ") is not allowed: it must be a finite, non-zero vector");
    const Vec2 centre_line =
        (particles.pos.row(particles.index_of(b[k])) - particles.pos.row(particles.index_of(a[k])))
            .transpose();
    if (std::abs(unit.dot(centre_line)) < 1e-6 * centre_line.norm())
      fail_input("joint normal[", k, "] = (", normal[k].x(), ", ", normal[k].y(),
                 ") is not allowed: it is perpendicular to the centre line of tags ", a[k], " and ",
                 b[k], ", so which side each particle is on is undefined");
    if (bonded[k] > 1)
      fail_input("bonded[", k, "] = ", int(bonded[k]), " is not allowed: it must be 0 or 1");
    keys.push_back(pair_key(a[k], b[k]));
  }
  keys.insert(keys.end(), joints_.key.begin(), joints_.key.end());
  std::sort(keys.begin(), keys.end());
  const auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end())
    fail_input("particle tags ", (*dup >> 32), " and ", (*dup & 0xffffffffu),
               " would get two smooth joints: one joint per pair is allowed");
  for (Index q = 0; q < bonds_.size(); ++q) {
    if (bonds_.state[q] != kBonded) continue;
    if (std::binary_search(keys.begin(), keys.end(), pair_key(bonds_.ta[q], bonds_.tb[q])))
      fail_input("particle tags ", bonds_.ta[q], " and ", bonds_.tb[q],
                 " have a parallel bond and would get a smooth joint too: a pair is either "
                 "inside a grain (bond) or across a grain boundary (joint)");
  }

  JointTable& J = joints_;
  for (std::size_t k = 0; k < nj; ++k) {
    const Index ia = particles.index_of(a[k]), ib = particles.index_of(b[k]);
    Vec2 n;
    unit_direction(normal[k], n);  // checked above
    // surface 2 is the side n̂_j points into: make it the side of the second particle
    if (n.dot((particles.pos.row(ib) - particles.pos.row(ia)).transpose()) < 0.0) n = -n;
    J.ta.push_back(a[k]);
    J.tb.push_back(b[k]);
    J.i.push_back(ia);
    J.j.push_back(ib);
    J.key.push_back(pair_key(a[k], b[k]));
    J.params.push_back(params[k]);
    J.area.push_back(2.0 * rmul[k] * std::min(particles.radius[ia], particles.radius[ib]) *
                     model.thickness);
    J.nx.push_back(n.x());
    J.ny.push_back(n.y());
    JointVars v;
    v.state = bonded[k] ? kJointBonded : kJointUnbonded;
    J.vars.push_back(v);
    J.slip.push_back(0);
    J.fresh.push_back(0);
    J.released.push_back(0.0);
    for (auto* col : {&J.fx, &J.fy, &J.mi, &J.mj}) col->push_back(0.0);
  }
  J.sorted_keys = J.key;
  std::sort(J.sorted_keys.begin(), J.sorted_keys.end());
  invalidate_lists();
}

void Simulation::refresh_joints(Index n) {
  // joints live as long as both particles; refresh rows from tags
  JointTable& J = joints_;
  bool all_alive = true;
  keep_.assign(static_cast<std::size_t>(J.size()), 1);
  for (Index q = 0; q < J.size(); ++q) {
    if (particles.contains(J.ta[q]) && particles.contains(J.tb[q])) {
      J.i[q] = particles.rtag[J.ta[q]];
      J.j[q] = particles.rtag[J.tb[q]];
    } else {
      keep_[q] = 0;
      all_alive = false;
    }
  }
  if (!all_alive) {
    J.compact(keep_);
    J.sorted_keys = J.key;
    std::sort(J.sorted_keys.begin(), J.sorted_keys.end());
  }
  detail::build_adjacency(n, J.i, J.j, J.adj_start, J.adj, grid_.cursor);
}

void Simulation::exclude_joint_pairs() {
  const std::vector<std::uint64_t>& keys = joints_.sorted_keys;
  if (keys.empty()) return;  // a scene without joints pays nothing
  ContactTable& C = contacts_;
  std::size_t w = 0;
  for (std::size_t c = 0; c < C.i.size(); ++c) {
    const std::uint64_t k = pair_key(particles.tag[C.i[c]], particles.tag[C.j[c]]);
    if (std::binary_search(keys.begin(), keys.end(), k)) continue;
    C.i[w] = C.i[c];
    C.j[w] = C.j[c];
    ++w;
  }
  C.i.resize(w);
  C.j.resize(w);
}

Index Simulation::compute_joint_forces(Real dt, bool track, Real& strain, Real& slip,
                                       Real& broken) {
  JointTable& J = joints_;
  const Index nj = J.size();
  const Index nchunk = n_chunks(nj);
  chunk_g_.assign(static_cast<std::size_t>(nchunk), 0.0);
  chunk_h_.assign(static_cast<std::size_t>(nchunk), 0.0);
  chunk_i_.assign(static_cast<std::size_t>(nchunk), 0.0);
  Index failed = 0;
  const Real* px = particles.pos.data();
  const Real* pv = particles.vel.data();
  const Real* pw = particles.spin.data();
  const Real* pr = particles.radius.data();
#pragma omp parallel for schedule(static) num_threads(threads_) if (nchunk > 1) \
    reduction(+ : failed)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real e = 0.0, dissipated = 0.0, lost = 0.0;
    const Index q1 = std::min(nj, (ch + 1) * kChunk);
    for (Index q = ch * kChunk; q < q1; ++q) {
      const Index i = J.i[q], j = J.j[q];
      const JointGeometry g = joint_geometry(px, pr, i, j);
      // velocity of each body's material point at x_c: v + ω ẑ × r
      const Real dux = (pv[2 * j] - pw[j] * g.rjy) - (pv[2 * i] - pw[i] * g.riy);
      const Real duy = (pv[2 * j + 1] + pw[j] * g.rjx) - (pv[2 * i + 1] + pw[i] * g.rix);
      const Real nx = J.nx[q], ny = J.ny[q];
      const Real sx = -ny, sy = nx;  // ŝ = ẑ × n̂_j
      const Real dun = -(dux * nx + duy * ny) * dt;
      const Real dus = (dux * sx + duy * sy) * dt;
      const JointUpdate u =
          SmoothJointEvaluator::update(dun, dus, J.vars[q], J.params[q], J.area[q]);
      J.vars[q] = u.v;
      J.slip[q] = u.slip ? 1 : 0;
      const Real fx = u.v.fn * nx + u.v.fs * sx, fy = u.v.fn * ny + u.v.fs * sy;  // on j
      J.fx[q] = fx;
      J.fy[q] = fy;
      J.mi[q] = -(g.rix * fy - g.riy * fx);
      J.mj[q] = g.rjx * fy - g.rjy * fx;
      if (u.failed) {
        J.fresh[q] = 1;
        J.released[q] = u.released;
        lost += u.released;
        ++failed;
      }
      if (track) {
        e += SmoothJointEvaluator::energy(u.v.fn, u.v.fs, J.params[q], J.area[q]);
        dissipated += u.dissipated;
      }
    }
    chunk_g_[ch] = e;
    chunk_h_[ch] = dissipated;
    chunk_i_[ch] = lost;
  }
  strain = sum_in_order(chunk_g_, nchunk);
  slip = sum_in_order(chunk_h_, nchunk);
  broken = sum_in_order(chunk_i_, nchunk);
  return failed;
}

void Simulation::log_fresh_joint_breaks() {
  JointTable& J = joints_;
  const ParticleState& P = particles;
  for (Index q = 0; q < J.size(); ++q) {
    if (!J.fresh[q]) continue;
    J.fresh[q] = 0;
    const Index i = J.i[q], j = J.j[q];
    const JointGeometry g = joint_geometry(P.pos.data(), P.radius.data(), i, j);
    CrackEvent ev;
    ev.step = step_;
    ev.time = time_;
    ev.x = P.pos(i, 0) + g.rix;
    ev.y = P.pos(i, 1) + g.riy;
    ev.tag_a = J.ta[q];
    ev.tag_b = J.tb[q];
    ev.family = kSmoothJoint;
    ev.mode = J.vars[q].state == kJointBrokeTension ? kTension : kShear;
    ev.angle = detail::crack_angle(J.nx[q], J.ny[q]);  // the crack runs along the joint plane
    ev.grain_a = P.grain[i];
    ev.grain_b = P.grain[j];
    ev.mineral_a = P.mineral[i];
    ev.mineral_b = P.mineral[j];
    ev.energy = J.released[q];
    cracks_.push_back(ev);
  }
}

}  // namespace gbm
