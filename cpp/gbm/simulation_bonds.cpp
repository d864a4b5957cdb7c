// Parallel bonds: installation, the bond loop, compaction at rebuild and the crack log.
#include <algorithm>
#include <cmath>

#include "gbm/core/errors.hpp"
#include "gbm/simulation.hpp"
#include "gbm/simulation_detail.hpp"

namespace gbm {

using detail::kChunk;
using detail::n_chunks;
using detail::sum_in_order;

void Simulation::add_parallel_bonds(const std::vector<Tag>& a, const std::vector<Tag>& b,
                                    const std::vector<BondParams>& params,
                                    const std::vector<Real>& rmul) {
  const std::size_t nb = a.size();
  if (b.size() != nb || params.size() != nb || rmul.size() != nb)
    fail_input("bond arrays must have the same length: tags_a ", a.size(), ", tags_b ", b.size(),
               ", parameters ", params.size(), ", pb_rmul ", rmul.size());
  std::vector<std::uint64_t> keys;
  keys.reserve(nb + bonds_.ta.size());
  for (std::size_t k = 0; k < nb; ++k) {
    detail::require_link(particles, a[k], b[k], k, "bond");
    const BondParams& p = params[k];
    detail::require_non_negative_at("pb_kn", k, p.kn);
    detail::require_non_negative_at("pb_ks", k, p.ks);
    detail::require_non_negative_at("pb_ten", k, p.ten);
    detail::require_non_negative_at("pb_coh", k, p.coh);
    detail::require_non_negative_at("tan(pb_fa)", k, p.tan_fa);
    detail::require_non_negative_at("pb_mcf", k, p.mcf);
    if (p.mcf > 1.0)
      fail_input("pb_mcf[", k, "] = ", p.mcf, " is not allowed: it must lie in [0, 1]");
    detail::require_positive_at("pb_rmul", k, rmul[k]);
    keys.push_back(pair_key(a[k], b[k]));
  }
  for (Index k = 0; k < bonds_.size(); ++k)
    if (bonds_.state[k] == kBonded) keys.push_back(pair_key(bonds_.ta[k], bonds_.tb[k]));
  std::sort(keys.begin(), keys.end());
  const auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end())
    fail_input("particle tags ", (*dup >> 32), " and ", (*dup & 0xffffffffu),
               " would get two parallel bonds: one bond per pair is allowed");
  for (std::size_t k = 0; k < nb; ++k)
    if (std::binary_search(joints_.sorted_keys.begin(), joints_.sorted_keys.end(),
                           pair_key(a[k], b[k])))
      fail_input("particle tags ", a[k], " and ", b[k],
                 " have a smooth joint and would get a parallel bond too: a pair is either "
                 "inside a grain (bond) or across a grain boundary (joint)");
  for (std::size_t k = 0; k < nb; ++k) {
    const Index ia = particles.index_of(a[k]), ib = particles.index_of(b[k]);
    bonds_.ta.push_back(a[k]);
    bonds_.tb.push_back(b[k]);
    bonds_.i.push_back(ia);
    bonds_.j.push_back(ib);
    bonds_.params.push_back(params[k]);
    bonds_.section.push_back(
        BondSection::of(rmul[k], particles.radius[ia], particles.radius[ib], model.thickness));
    bonds_.fn.push_back(0.0);
    bonds_.fs.push_back(0.0);
    bonds_.m.push_back(0.0);
    bonds_.state.push_back(kBonded);
  }
  invalidate_lists();
}

void Simulation::pairs_within_gap(Real gap, std::vector<Tag>& a, std::vector<Tag>& b) {
  require_non_negative("gap", gap);
  std::vector<Index> first, second;
  CellGrid grid;
  build_pairs(particles.pos, particles.radius, gap, grid, first, second);
  // pairs already linked (an intact bond or a joint) are not candidates
  std::vector<std::uint64_t> linked = joints_.sorted_keys;
  for (Index q = 0; q < bonds_.size(); ++q)
    if (bonds_.state[q] == kBonded) linked.push_back(pair_key(bonds_.ta[q], bonds_.tb[q]));
  std::sort(linked.begin(), linked.end());
  a.clear();
  b.clear();
  for (std::size_t k = 0; k < first.size(); ++k) {  // build_pairs: d < R_a + R_b + gap
    const Tag ta = particles.tag[first[k]], tb = particles.tag[second[k]];
    if (std::binary_search(linked.begin(), linked.end(), pair_key(ta, tb))) continue;
    a.push_back(std::min(ta, tb));
    b.push_back(std::max(ta, tb));
  }
}

void Simulation::refresh_bonds(Index n) {
  // drop failed bonds and bonds whose particle was removed; refresh rows from tags
  BondTable& B = bonds_;
  keep_.assign(static_cast<std::size_t>(B.size()), 0);
  for (Index b = 0; b < B.size(); ++b) {
    const Tag ta = B.ta[b], tb = B.tb[b];
    const bool alive = particles.contains(ta) && particles.contains(tb);
    keep_[b] = (B.state[b] == kBonded && alive) ? 1 : 0;
    if (alive) {
      B.i[b] = particles.rtag[ta];
      B.j[b] = particles.rtag[tb];
    }
  }
  B.compact(keep_);
  detail::build_adjacency(n, B.i, B.j, B.adj_start, B.adj, grid_.cursor);
}

Index Simulation::compute_bond_forces(Real dt, bool track, Real& strain, Real& broken) {
  BondTable& B = bonds_;
  const Index nb = B.size();
  const Index nchunk = n_chunks(nb);
  chunk_e_.assign(static_cast<std::size_t>(nchunk), 0.0);
  chunk_f_.assign(static_cast<std::size_t>(nchunk), 0.0);
  Index failed = 0;
  const Real* px = particles.pos.data();
  const Real* pv = particles.vel.data();
  const Real* pw = particles.spin.data();
  const Real* pr = particles.radius.data();
#pragma omp parallel for schedule(static) num_threads(threads_) if (nchunk > 1) \
    reduction(+ : failed)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real e = 0.0, lost = 0.0;
    const Index b1 = std::min(nb, (ch + 1) * kChunk);
    for (Index b = ch * kChunk; b < b1; ++b) {
      if (B.state[b] != kBonded) continue;  // failed, waiting for compaction: no force
      const Index i = B.i[b], j = B.j[b];
      const Real dx = px[2 * j] - px[2 * i], dy = px[2 * j + 1] - px[2 * i + 1];
      const Real d = std::sqrt(dx * dx + dy * dy);
      const Real inv_d = d > 0.0 ? 1.0 / d : 0.0;  // one division, not two
      const Real nx = d > 0.0 ? dx * inv_d : 1.0, ny = dy * inv_d;
      const Real gap = d - pr[i] - pr[j];
      const Real ai = pr[i] + 0.5 * gap, aj = pr[j] + 0.5 * gap;
      const Real dvx = pv[2 * j] - pv[2 * i], dvy = pv[2 * j + 1] - pv[2 * i + 1];
      const Real vn = dvx * nx + dvy * ny;
      const Real vt = -dvx * ny + dvy * nx - pw[j] * aj - pw[i] * ai;
      const BondUpdate u =
          ParallelBondEvaluator::update(vn * dt, vt * dt, (pw[j] - pw[i]) * dt, B.fn[b], B.fs[b],
                                        B.m[b], B.params[b], B.section[b]);
      B.fn[b] = u.fn;
      B.fs[b] = u.fs;
      B.m[b] = u.m;
      B.fx[b] = u.fn * nx - u.fs * ny;
      B.fy[b] = u.fn * ny + u.fs * nx;
      B.mi[b] = -ai * u.fs - u.m;
      B.mj[b] = -aj * u.fs + u.m;
      if (u.state != kBonded) {
        B.state[b] = u.state;
        B.fresh[b] = 1;
        B.released[b] = u.energy;
        lost += u.energy;
        ++failed;
      } else if (track) {
        e += ParallelBondEvaluator::energy(u.fn, u.fs, u.m, B.params[b], B.section[b]);
      }
    }
    chunk_e_[ch] = e;
    chunk_f_[ch] = lost;
  }
  strain = sum_in_order(chunk_e_, nchunk);
  broken = sum_in_order(chunk_f_, nchunk);
  return failed;
}

void Simulation::log_fresh_breaks() {
  BondTable& B = bonds_;
  const ParticleState& P = particles;
  for (Index b = 0; b < B.size(); ++b) {
    if (!B.fresh[b]) continue;
    B.fresh[b] = 0;
    const Index i = B.i[b], j = B.j[b];
    const Vec2 d = (P.pos.row(j) - P.pos.row(i)).transpose();
    const Real len = d.norm();
    const Vec2 n = len > 0.0 ? Vec2(d / len) : Vec2(1.0, 0.0);
    const Real ai = P.radius[i] + 0.5 * (len - P.radius[i] - P.radius[j]);
    CrackEvent ev;
    ev.step = step_;
    ev.time = time_;
    ev.x = P.pos(i, 0) + ai * n.x();
    ev.y = P.pos(i, 1) + ai * n.y();
    ev.tag_a = B.ta[b];
    ev.tag_b = B.tb[b];
    ev.family = kParallelBond;
    ev.mode = B.state[b] == kBrokeTension ? kTension : kShear;
    ev.angle = detail::crack_angle(n.x(), n.y());  // the crack runs across the bond
    ev.grain_a = P.grain[i];
    ev.grain_b = P.grain[j];
    ev.mineral_a = P.mineral[i];
    ev.mineral_b = P.mineral[j];
    ev.energy = B.released[b];
    cracks_.push_back(ev);
  }
}

}  // namespace gbm
