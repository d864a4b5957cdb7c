#include "gbm/core/morton.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace gbm {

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

std::vector<Index> morton_order(const ParticleState& p) {
  const Index n = p.size();
  const Real x0 = p.pos.col(0).minCoeff(), y0 = p.pos.col(1).minCoeff();
  const Real extent = std::max(p.pos.col(0).maxCoeff() - x0, p.pos.col(1).maxCoeff() - y0);
  if (!std::isfinite(extent)) return {};
  // cells of one largest diameter, but never more than 2^31 per side
  const Real cell = std::max(2.0 * p.radius.maxCoeff(), extent / 2147483647.0);
  std::vector<std::pair<std::uint64_t, Tag>> code(static_cast<std::size_t>(n));
  for (Index r = 0; r < n; ++r) {
    const auto ix =
        static_cast<std::uint64_t>(std::min<Real>(4294967295.0, (p.pos(r, 0) - x0) / cell));
    const auto iy =
        static_cast<std::uint64_t>(std::min<Real>(4294967295.0, (p.pos(r, 1) - y0) / cell));
    code[r] = {spread_bits(ix) | (spread_bits(iy) << 1), p.tag[r]};
  }
  std::vector<Index> order(static_cast<std::size_t>(n));
  for (Index r = 0; r < n; ++r) order[r] = r;
  // ties (same cell) in tag order: the result depends on positions and tags only
  std::sort(order.begin(), order.end(), [&code](Index a, Index b) { return code[a] < code[b]; });
  return order;
}

}  // namespace gbm
