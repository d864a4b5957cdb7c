// Family 1: linear frictional contacts between discs (PFC `linear`), the contact loop.
//
// Each chunk is done in blocks of kBlock contacts by a branch-free pass that the compiler
// vectorises (an open contact's lanes are computed, then set to zero by a select): pair_frame
// and LinearEvaluator are written with selects for it. IEEE +, −, ×, ÷ and √ round the same in
// a vector lane as in a scalar, so the forces are the scalar law's bit for bit; the energy
// terms go to scratch and are summed in contact order.
#include <algorithm>
#include <cmath>

#include "gbm/forces/chunks.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/forces/pair_frame.hpp"
#include "gbm/models/linear.hpp"

namespace gbm {
namespace {

constexpr Index kBlock = 64;  // contacts per block: its energy scratch, 1 KB, stays in L1

/// The particle columns the loop reads.
struct ParticleView {
  const Real *px, *pv, *pw, *pr;  ///< (N×2) m, (N×2) m/s, (N) rad/s, (N) m
};

/// One block's per-contact energy terms (energy tracking only), (kBlock) each.
struct EnergyScratch {
  alignas(64) Real strain[kBlock];    ///< J, stored in the springs
  alignas(64) Real friction[kBlock];  ///< J, lost to slip or released by an opening contact
};

/// The law on the table's rows c0 … c0 + n − 1 (n ≤ kBlock). Track: also the per-contact
/// strain energy and friction dissipation (LinearEvaluator's) into e. Out of line:
/// inlined into its caller, the loop is no longer vectorised by GCC 12.
template <bool Track>
[[gnu::noinline]] void evaluate_block(ContactTable& C, Index c0, Index n, Real dt,
                                      const ParticleView& p, EnergyScratch& e) {
  const Index* ii = C.i.data() + c0;
  const Index* jj = C.j.data() + c0;
  Real* fn_out = C.fn.data() + c0;
  Real* fs_io = C.fs.data() + c0;
  Real* fx_out = C.fx.data() + c0;
  Real* fy_out = C.fy.data() + c0;
  Real* mi_out = C.mi.data() + c0;
  Real* mj_out = C.mj.data() + c0;
  const Real* kn_in = C.kn.data() + c0;
  const Real* ks_in = C.ks.data() + c0;
  const Real* mu_in = C.mu.data() + c0;
#pragma omp simd
  for (Index k = 0; k < n; ++k) {
    const Index a = ii[k], b = jj[k];
    const Real dx = p.px[2 * b] - p.px[2 * a], dy = p.px[2 * b + 1] - p.px[2 * a + 1];
    const Real ri = p.pr[a], rj = p.pr[b];
    const Real sum_r = ri + rj;
    const Real d2 = dx * dx + dy * dy;
    const bool touching = d2 < sum_r * sum_r;
    // every lane forms the contact's law, an open one (not touching) is zeroed after
    const PairFrame f = pair_frame(dx, dy, std::sqrt(d2));
    const Real overlap = sum_r - f.d;
    const Real ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
    // relative velocity of j w.r.t. i at the contact point, along t̂ = (−ny, nx)
    const Real vt = (p.pv[2 * b] - p.pv[2 * a]) * (-f.ny) +
                    (p.pv[2 * b + 1] - p.pv[2 * a + 1]) * f.nx - p.pw[b] * aj - p.pw[a] * ai;
    const Real fs_old = fs_io[k], kn = kn_in[k], ks = ks_in[k];
    const LinearUpdate u = LinearEvaluator::update(overlap, vt * dt, fs_old, kn, ks, mu_in[k]);
    const Real fn = u.fn, fs = u.fs;
    const Real fx = fn * f.nx - fs * f.ny;
    const Real fy = fn * f.ny + fs * f.nx;
    const Real mi = -ai * fs, mj = -aj * fs;
    if constexpr (Track) {
      // a contact that opened gives back its shear spring's energy as friction
      const Real shear_held = 0.5 * fs_old * fs_old / ks;
      const Real released = fs_old != 0.0 ? shear_held : 0.0;
      e.strain[k] = touching ? LinearEvaluator::energy(fn, fs, kn, ks) : 0.0;
      e.friction[k] = touching ? u.dissipated : released;
    }
    fn_out[k] = touching ? fn : 0.0;
    fs_io[k] = touching ? fs : 0.0;
    fx_out[k] = touching ? fx : 0.0;
    fy_out[k] = touching ? fy : 0.0;
    mi_out[k] = touching ? mi : 0.0;
    mj_out[k] = touching ? mj : 0.0;
  }
}

template <bool Track>
void contact_chunk(const ParticleView& p, ContactTable& C, Index c_begin, Index c_end, Real dt,
                   Real& strain, Real& friction) {
  EnergyScratch e;
  for (Index c0 = c_begin; c0 < c_end; c0 += kBlock) {
    const Index n = std::min(kBlock, c_end - c0);
    evaluate_block<Track>(C, c0, n, dt, p, e);
    if constexpr (Track) {
      for (Index k = 0; k < n; ++k) {  // in contact order, as the scalar loop added them
        strain += e.strain[k];
        friction += e.friction[k];
      }
    }
  }
}

}  // namespace

FamilyTotals linear_contact_forces(const Model& model, State& state, Workspace& work, Real dt,
                                   int threads) {
  const ParticleState& P = state.particles;
  ContactTable& C = state.contacts;
  const Index nc = C.size();
  const bool track = model.track_energy;
  const Index nchunk = n_chunks(nc);
  work.sum_a.assign(static_cast<std::size_t>(nchunk), 0.0);  // strain energy
  work.sum_b.assign(static_cast<std::size_t>(nchunk), 0.0);  // friction dissipation
  const ParticleView p{P.pos.data(), P.vel.data(), P.spin.data(), P.radius.data()};

#pragma omp parallel for schedule(static) num_threads(threads) if (nchunk > 1)
  for (Index ch = 0; ch < nchunk; ++ch) {
    Real strain = 0.0, friction = 0.0;
    const Index c0 = ch * kChunk, c1 = std::min(nc, c0 + kChunk);
    if (track)
      contact_chunk<true>(p, C, c0, c1, dt, strain, friction);
    else
      contact_chunk<false>(p, C, c0, c1, dt, strain, friction);
    work.sum_a[ch] = strain;
    work.sum_b[ch] = friction;
  }
  FamilyTotals t;
  t.strain = sum_in_order(work.sum_a, nchunk);
  t.dissipated = sum_in_order(work.sum_b, nchunk);
  return t;
}

}  // namespace gbm
