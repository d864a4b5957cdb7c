// What the link tables share: the role of a column, and compaction driven by a table's column
// list (each table lists its columns once, in a visit_*_columns function).
#pragma once

#include <cstdint>
#include <type_traits>
#include <vector>

namespace gbm {

/// A kept column holds per-link state that survives a compaction row by row; a per-step column
/// is rewritten by every force evaluation and restarts at zero.
enum ColumnRole : std::uint8_t { kKept, kPerStep };

/// Keep the rows where keep[r] != 0 (order preserved) in every kept column of `table`; every
/// per-step column becomes that many zeros. `visit(f, table)` calls f(name, role, column).
template <class Visit, class Table>
void compact_columns(Visit&& visit, Table& table, const std::vector<std::uint8_t>& keep) {
  std::size_t kept = 0;
  for (const std::uint8_t k : keep) kept += k ? 1 : 0;
  visit(
      [&keep, kept](const char*, ColumnRole role, auto& column) {
        using Value = typename std::decay_t<decltype(column)>::value_type;
        if (role == kPerStep) {
          column.assign(kept, Value{});
          return;
        }
        std::size_t w = 0;
        for (std::size_t r = 0; r < keep.size(); ++r)
          if (keep[r]) column[w++] = column[r];
        column.resize(w);
      },
      table);
}

}  // namespace gbm
