#include "gbm/contacts/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace gbm {

void CellGrid::build(const Vec2Array& pos, const RealArray& radius, Real skin) {
  const Index n = static_cast<Index>(radius.size());
  cell_of.resize(n);
  items.resize(n);
  if (n == 0) {
    nx = ny = 0;
    cell_start.assign(1, 0);
    return;
  }
  const Real xmin = pos.col(0).minCoeff(), xmax = pos.col(0).maxCoeff();
  const Real ymin = pos.col(1).minCoeff(), ymax = pos.col(1).maxCoeff();
  // coordinates near ±1e308 are finite but their span is not: one cell then (correct, slow)
  const Real wx = std::isfinite(xmax - xmin) ? xmax - xmin : 0.0;
  const Real wy = std::isfinite(ymax - ymin) ? ymax - ymin : 0.0;
  h = 2.0 * radius.maxCoeff() + skin;
  // cap the number of cells at ~4N + 64 (a sparse outlier would otherwise blow up memory)
  const Real cap = 4.0 * n + 64.0;
  // each side first (a line of discs far apart has a tiny product but a huge side), then area
  h = std::max({h, wx / cap, wy / cap});
  const Real ncells = (wx / h + 1.0) * (wy / h + 1.0);
  if (ncells > cap) h *= std::sqrt(ncells / cap) * 1.0001;
  nx = static_cast<int>(wx / h) + 1;
  ny = static_cast<int>(wy / h) + 1;
  x0 = xmin;
  y0 = ymin;
  const std::size_t nc = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  cell_start.assign(nc + 1, 0);
  for (Index p = 0; p < n; ++p) {
    // clamped as reals first: an offset beyond the int range is not castable
    const int cx = static_cast<int>(std::min<Real>(nx - 1, (pos(p, 0) - x0) / h));
    const int cy = static_cast<int>(std::min<Real>(ny - 1, (pos(p, 1) - y0) / h));
    cell_of[p] = cy * nx + cx;
    ++cell_start[cell_of[p] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_start[c + 1] += cell_start[c];
  // stable fill: particles keep ascending row order inside a cell (deterministic)
  cursor.assign(cell_start.begin(), cell_start.end() - 1);
  for (Index p = 0; p < n; ++p) items[cursor[cell_of[p]]++] = p;
}

void build_pairs(const Vec2Array& pos, const RealArray& radius, Real skin, CellGrid& grid,
                 std::vector<Index>& first, std::vector<Index>& second) {
  first.clear();
  second.clear();
  grid.build(pos, radius, skin);
  const int nx = grid.nx, ny = grid.ny;
  auto test = [&](Index a, Index b) {
    const Real dx = pos(b, 0) - pos(a, 0), dy = pos(b, 1) - pos(a, 1);
    const Real cut = radius[a] + radius[b] + skin;
    if (dx * dx + dy * dy < cut * cut) {
      first.push_back(a < b ? a : b);
      second.push_back(a < b ? b : a);
    }
  };
  // half stencil: own cell, then E, NW, N, NE (each unordered cell pair visited once)
  static constexpr int kOff[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const int c = cy * nx + cx;
      const Index b0 = grid.cell_start[c], b1 = grid.cell_start[c + 1];
      for (Index u = b0; u < b1; ++u) {
        const Index a = grid.items[u];
        for (Index v = u + 1; v < b1; ++v) test(a, grid.items[v]);
        for (const auto& off : kOff) {
          const int ox = cx + off[0], oy = cy + off[1];
          if (ox < 0 || ox >= nx || oy >= ny) continue;
          const int o = oy * nx + ox;
          for (Index v = grid.cell_start[o]; v < grid.cell_start[o + 1]; ++v)
            test(a, grid.items[v]);
        }
      }
    }
  }
}

void brute_force_pairs(const Vec2Array& pos, const RealArray& radius, Real skin,
                       std::vector<Index>& first, std::vector<Index>& second) {
  first.clear();
  second.clear();
  const Index n = static_cast<Index>(radius.size());
  for (Index a = 0; a < n; ++a)
    for (Index b = a + 1; b < n; ++b) {
      const Real dx = pos(b, 0) - pos(a, 0), dy = pos(b, 1) - pos(a, 1);
      const Real cut = radius[a] + radius[b] + skin;
      if (dx * dx + dy * dy < cut * cut) {
        first.push_back(a);
        second.push_back(b);
      }
    }
}

}  // namespace gbm
