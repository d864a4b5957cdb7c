// The gather: each particle's resultant force and moment from its links' slots.
#include <algorithm>
#include <cmath>

#include "gbm/forces/forces.hpp"

namespace gbm {

Index gather_forces(const Model& model, ParticleState& P, const GatherSources& sources,
                    int threads) {
  const Index n = P.size();
  const Real gx = model.gravity.x(), gy = model.gravity.y();
  Real* pf = P.force.data();
  Real* pm = P.moment.data();
  const Real* mass = P.mass.data();
  // one explicit call per source, each on a copy: a loop over the sources, reading their fields
  // through the array, made the bonded step measurably slower (bench/RESULTS.md, "The step as
  // phases")
  static_assert(kGatherSources == 4, "a new family adds its add() call below");
  const GatherSource s0 = sources[0], s1 = sources[1], s2 = sources[2], s3 = sources[3];
  Index bad = -1;  // a particle with a non-finite resultant (the largest row, any will do)
#pragma omp parallel for schedule(static) num_threads(threads) if (n > 4096) reduction(max : bad)
  for (Index k = 0; k < n; ++k) {
    Real sx = mass[k] * gx, sy = mass[k] * gy, sm = 0.0;
    // branch-free: the side bit picks the sign of the force and which moment applies (a
    // data-dependent branch here mispredicts about every other entry)
    const auto add = [&sx, &sy, &sm, k](const GatherSource src) {
      if (src.empty) return;  // the same for every particle: predicted, and often hoisted
      const Index e1 = src.start[k + 1];
      for (Index e = src.start[k]; e < e1; ++e) {
        const Index v = src.adj[e];
        const Index c = v >> 1;
        const Real sign = static_cast<Real>(2 * (v & 1) - 1);  // +1 on j, −1 on i (exact)
        const Real* m = (v & 1) ? src.mj : src.mi;
        sx += sign * src.fx[c];
        sy += sign * src.fy[c];
        sm += m[c];
      }
    };
    add(s0);  // linear contacts
    add(s1);  // parallel bonds
    add(s2);  // smooth joints
    add(s3);  // flat joints
    pf[2 * k] = sx;
    pf[2 * k + 1] = sy;
    pm[k] = sm;
    if (!std::isfinite(sx + sy + sm)) bad = std::max(bad, k);
  }
  return bad;
}

}  // namespace gbm
