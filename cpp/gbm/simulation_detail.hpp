// Helpers shared by the Simulation sources (not part of the public surface).
#pragma once

#include <cmath>
#include <vector>

#include "gbm/core/errors.hpp"
#include "gbm/core/state.hpp"
#include "gbm/core/types.hpp"

namespace gbm::detail {

// Work is split into fixed chunks whatever the thread count; each chunk's partial sums are added
// in chunk order, so reductions are bit-identical for 1 or N threads.
constexpr Index kChunk = 1024;
inline Index n_chunks(Index n) { return (n + kChunk - 1) / kChunk; }

inline Real sum_in_order(const std::vector<Real>& v, std::size_t n) {
  Real s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += v[k];
  return s;
}

/// Direction of a crack line perpendicular to the unit normal n, in [0, π) from the x axis.
inline Real crack_angle(Real nx, Real ny) {
  constexpr Real pi = 3.14159265358979323846;
  Real ang = std::atan2(nx, -ny);  // direction of ẑ × n̂ = (−n_y, n_x)
  if (ang < 0.0) ang += pi;
  if (ang >= pi) ang -= pi;
  return ang;
}

/// CSR adjacency of a pair table in ascending pair order (a fixed summation order for the
/// gather): start (N + 1) offsets, adj (2P) entries 2p + side (side 0: first row, 1: second).
inline void build_adjacency(Index n, const std::vector<Index>& first,
                            const std::vector<Index>& second, std::vector<Index>& start,
                            std::vector<Index>& adj, std::vector<Index>& cursor) {
  const Index np = static_cast<Index>(first.size());
  start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (Index p = 0; p < np; ++p) {
    ++start[first[p] + 1];
    ++start[second[p] + 1];
  }
  for (Index k = 0; k < n; ++k) start[k + 1] += start[k];
  adj.resize(2 * static_cast<std::size_t>(np));
  cursor.assign(start.begin(), start.end() - 1);
  for (Index p = 0; p < np; ++p) {
    adj[cursor[first[p]]++] = 2 * p;
    adj[cursor[second[p]]++] = 2 * p + 1;
  }
}

/// Link k (a bond or a joint, `what`) between tags a and b: both exist and differ.
inline void require_link(const ParticleState& p, Tag a, Tag b, std::size_t k, const char* what) {
  p.index_of(a);  // throws for a missing tag
  p.index_of(b);
  if (a == b) fail_input(what, " ", k, " joins particle tag ", a, " to itself");
}

/// Per-link parameter `name`[k]: finite and >= 0.
inline void require_non_negative_at(const char* name, std::size_t k, Real v) {
  if (!(v >= 0.0) || !std::isfinite(v))
    fail_input(name, "[", k, "] = ", v, " is not allowed: it must be finite and >= 0");
}

/// Per-link parameter `name`[k]: finite and > 0.
inline void require_positive_at(const char* name, std::size_t k, Real v) {
  if (!(v > 0.0) || !std::isfinite(v))
    fail_input(name, "[", k, "] = ", v, " is not allowed: it must be finite and > 0");
}

}  // namespace gbm::detail
