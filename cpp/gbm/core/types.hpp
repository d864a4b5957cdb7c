// Basic numeric types of the engine. The only engine header that includes Eigen directly.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace gbm {

using Real = double;
using Index = std::int32_t;  // particle / contact index inside the current arrays
using Tag = std::int64_t;    // stable particle identity, survives re-sorting and removal

using Vec2 = Eigen::Matrix<Real, 2, 1>;
/// N×2 row-major array: one row per particle, so numpy sees it as a C-contiguous (N, 2) view.
using Vec2Array = Eigen::Matrix<Real, Eigen::Dynamic, 2, Eigen::RowMajor>;
using RealArray = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
using TagArray = Eigen::Matrix<Tag, Eigen::Dynamic, 1>;
using IntArray = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>;
using FlagArray = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>;

/// 2D cross product a × b (the z component).
inline Real cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The unit vector along v, scaled first so that tiny or huge (finite) components do not
/// underflow or overflow the norm. False for a zero or non-finite v.
inline bool unit_direction(const Vec2& v, Vec2& out) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return false;  // max() would hide a NaN
  const Real scale = std::max(std::abs(v.x()), std::abs(v.y()));
  if (!(scale > 0.0) || !(scale <= std::numeric_limits<Real>::max())) return false;
  out = v / scale;
  out /= out.norm();
  return true;
}

/// Key of an unordered particle pair: smaller tag in the high word. Tags must be < 2^31.
inline std::uint64_t pair_key(Tag a, Tag b) {
  const auto lo = static_cast<std::uint64_t>(a < b ? a : b);
  const auto hi = static_cast<std::uint64_t>(a < b ? b : a);
  return (lo << 32) | hi;
}

}  // namespace gbm
