// A block of pairs' inputs gathered into contiguous scratch: the indirect loads of a link loop
// done once, in a scalar pass, so that the law can then be evaluated by a branch-free pass the
// compiler vectorises (forces/linear_contacts.cpp; a bond loop so built was slower,
// bench/RESULTS.md). Every lane of such a pass does the scalar law's operations in the same
// order, and IEEE +, −, ×, ÷ and √ round the same in a vector lane as in a scalar, so its
// results are the scalar law's bit for bit.
#pragma once

#include "gbm/core/types.hpp"

namespace gbm {

constexpr Index kPairBlock = 64;  // pairs per block: 10 columns × 64 × 8 B = 5 KB, in L1

/// One block's gathered inputs and per-pair scratch, (kPairBlock) each.
struct PairBlock {
  alignas(64) Real dx[kPairBlock], dy[kPairBlock];    ///< m, x_j − x_i
  alignas(64) Real ri[kPairBlock], rj[kPairBlock];    ///< m, radii
  alignas(64) Real dvx[kPairBlock], dvy[kPairBlock];  ///< m/s, v_j − v_i
  alignas(64) Real wi[kPairBlock], wj[kPairBlock];    ///< rad/s, spins
  alignas(64) Real energy[kPairBlock];                ///< J, a per-pair energy term
  alignas(64) Real lost[kPairBlock];                  ///< J, a per-pair dissipated energy
};

/// The particle columns a pair loop reads.
struct ParticleView {
  const Real *px, *pv, *pw, *pr;  ///< (N×2) m, (N×2) m/s, (N) rad/s, (N) m
};

/// Gathers pairs (pi[c], pj[c]) for c = c0 … c0 + n − 1 into g (n ≤ kPairBlock).
inline void gather_pairs(const ParticleView& p, const Index* pi, const Index* pj, Index c0, Index n,
                         PairBlock& g) {
  for (Index k = 0; k < n; ++k) {
    const Index a = pi[c0 + k], b = pj[c0 + k];
    g.dx[k] = p.px[2 * b] - p.px[2 * a];
    g.dy[k] = p.px[2 * b + 1] - p.px[2 * a + 1];
    g.ri[k] = p.pr[a];
    g.rj[k] = p.pr[b];
    g.dvx[k] = p.pv[2 * b] - p.pv[2 * a];
    g.dvy[k] = p.pv[2 * b + 1] - p.pv[2 * a + 1];
    g.wi[k] = p.pw[a];
    g.wj[k] = p.pw[b];
  }
}

}  // namespace gbm
