// Fixed-chunk reductions: work is split into chunks of kChunk items whatever the thread count,
// and each chunk's partial sums are added in chunk order, so every total is bit-identical for
// 1 or N threads.
#pragma once

#include <vector>

#include "gbm/core/types.hpp"

namespace gbm {

constexpr Index kChunk = 1024;

inline Index n_chunks(Index n) { return (n + kChunk - 1) / kChunk; }

/// The first n partial sums of v, added in order.
inline Real sum_in_order(const std::vector<Real>& v, std::size_t n) {
  Real s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += v[k];
  return s;
}

}  // namespace gbm
