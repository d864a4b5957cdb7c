// One crack event from a failed link: what the crack log records of it.
#pragma once

#include <vector>

#include "gbm/core/cracks.hpp"
#include "gbm/core/state.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

/// Direction of a crack line perpendicular to the unit normal n, in [0, π) from the x axis.
inline Real crack_angle(Real nx, Real ny) {
  constexpr Real pi = 3.14159265358979323846;
  Real ang = std::atan2(nx, -ny);  // direction of ẑ × n̂ = (−n_y, n_x)
  if (ang < 0.0) ang += pi;
  if (ang >= pi) ang -= pi;
  return ang;
}

/// The event of the link between rows i and j (tags ta, tb) failing now at the contact point
/// (x, y), its crack line at `angle`, releasing `energy` J; grains and minerals from the rows.
inline CrackEvent crack_event(const ParticleState& p, const Clock& clock, Index i, Index j, Tag ta,
                              Tag tb, CrackFamily family, CrackMode mode, Real x, Real y,
                              Real angle, Real energy) {
  CrackEvent ev;
  ev.step = clock.step;
  ev.time = clock.time;
  ev.x = x;
  ev.y = y;
  ev.tag_a = ta;
  ev.tag_b = tb;
  ev.family = family;
  ev.mode = mode;
  ev.angle = angle;
  ev.grain_a = p.grain[i];
  ev.grain_b = p.grain[j];
  ev.mineral_a = p.mineral[i];
  ev.mineral_b = p.mineral[j];
  ev.energy = energy;
  return ev;
}

/// Log the crack of every link of `table` that failed in the last pass (its `fresh` flag, which
/// is cleared), in table order: `event(k)` makes link k's CrackEvent.
template <class Table, class MakeEvent>
void log_fresh_links(Table& table, std::vector<CrackEvent>& log, MakeEvent event) {
  for (Index k = 0; k < table.size(); ++k) {
    if (!table.fresh[k]) continue;
    table.fresh[k] = 0;
    log.push_back(event(k));
  }
}

}  // namespace gbm
