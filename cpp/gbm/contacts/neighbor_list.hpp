// Uniform cell list feeding a Verlet pair list with skin (pairs stored once, i < j).
#pragma once

#include <vector>

#include "gbm/core/types.hpp"

namespace gbm {

/// Particles binned into square cells of edge ≥ 2·Rmax + skin, counting-sorted by cell.
struct CellGrid {
  Real x0 = 0.0, y0 = 0.0;        ///< m, lower-left corner of cell (0, 0)
  Real h = 0.0;                   ///< m, cell edge
  int nx = 0, ny = 0;             ///< cells along x and y
  std::vector<Index> cell_start;  ///< (nx·ny + 1) offsets into `items`
  std::vector<Index> items;       ///< (N) particle rows ordered by cell
  std::vector<Index> cell_of;     ///< (N) cell of each particle
  std::vector<Index> cursor;      ///< (nx·ny) fill cursor, kept to avoid reallocation

  /// Bin the particles. The cell count is capped near 4N so a runaway particle cannot make the
  /// grid huge: the edge grows instead (correct, only slower).
  void build(const Vec2Array& pos, const RealArray& radius, Real skin);
};

/// Candidate pairs: all (i < j) with |x_i − x_j| < R_i + R_j + skin, in cell order.
void build_pairs(const Vec2Array& pos, const RealArray& radius, Real skin, CellGrid& grid,
                 std::vector<Index>& first, std::vector<Index>& second);

/// O(N²) reference for tests.
void brute_force_pairs(const Vec2Array& pos, const RealArray& radius, Real skin,
                       std::vector<Index>& first, std::vector<Index>& second);

}  // namespace gbm
