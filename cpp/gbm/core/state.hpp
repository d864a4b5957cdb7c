// SoA particle state (MuJoCo "data"): everything per disc that changes during a run.
#pragma once

#include <memory>
#include <vector>

#include "gbm/core/types.hpp"

namespace gbm {

/// Bit flags of ParticleState::fixity. A fixed component keeps its velocity; forces do not act on
/// it.
enum Fixity : std::uint8_t { kFixVx = 1, kFixVy = 2, kFixSpin = 4 };

/// What a per-particle array is, for the code that handles every array alike (resize, remove,
/// permute, checkpoint, the Python views): its one name (the numpy view and the checkpoint
/// dataset), its unit and whether a caller may write it directly.
struct FieldInfo {
  const char* name;  ///< e.g. "positions"
  const char* unit;  ///< SI unit, "" for none
  bool writeable;    ///< numpy may write through the view (radius, density, fixity: setters)
  const char* doc;   ///< one line for the Python docstring
};

/// Particle arrays, one entry per disc, all of length N. Rows may be re-sorted; `tag` is the stable
/// identity and `rtag` maps it back to the current row. Units SI; 2D discs of thickness t.
struct ParticleState {
  Vec2Array pos;      ///< (N×2) m, centre position at time t
  Vec2Array vel;      ///< (N×2) m/s, velocity at t − Δt/2 (leapfrog half step)
  Vec2Array force;    ///< (N×2) N, resultant force at t (contacts, bonds, walls, gravity)
  RealArray rot;      ///< (N) rad, rotation angle, counter-clockwise positive
  RealArray spin;     ///< (N) rad/s, angular velocity at t − Δt/2
  RealArray moment;   ///< (N) N·m, resultant moment at t
  RealArray radius;   ///< (N) m
  RealArray density;  ///< (N) kg/m³
  RealArray mass;     ///< (N) kg, ρ·π·R²·t
  RealArray inertia;  ///< (N) kg·m², ½·m·R² about the disc axis
  TagArray tag;       ///< (N) stable particle identity
  IntArray grain;     ///< (N) grain id, −1 when the particle belongs to no grain
  IntArray mineral;   ///< (N) mineral id, −1 when none
  FlagArray fixity;   ///< (N) Fixity bits

  std::vector<Index> rtag;  ///< (max tag + 1) tag → current row, −1 once removed
  Tag next_tag = 0;

  /// Set by the bindings once a numpy view of these arrays exists: a resize then retires the old
  /// buffers instead of freeing them, so a stale view writes into dead but valid memory.
  bool views_exported = false;

  Index size() const { return static_cast<Index>(radius.size()); }

  /// Append discs (validated); returns the first new tag. Mass and inertia follow from ρ, R, t.
  Tag add_discs(const Vec2Array& positions, const RealArray& radii, const RealArray& densities,
                Real thickness);

  /// Remove the rows whose flag is non-zero; rtag of the removed tags becomes −1.
  void remove(const std::vector<std::uint8_t>& remove_flag);

  /// Reorder the rows: new row r holds what row order[r] held (order must be a permutation;
  /// checked by the caller). Tags move with their rows; rtag is updated.
  void permute(const std::vector<Index>& order);

  /// InputError unless every disc's mass ρπR²t and inertia ½mR² are finite and > 0.
  static void check_masses(const RealArray& radii, const RealArray& densities, Real thickness);

  /// Recompute mass and inertia of every disc (after radius, density or thickness changed).
  void update_mass(Real thickness);

  /// Current row of a tag, or throws InputError naming the tag.
  Index index_of(Tag t) const;

  /// Resize every per-particle array to n rows (kept rows unchanged, new rows uninitialised),
  /// retiring the old buffers if numpy views exist. For restoring a checkpoint.
  void set_size(Index n);

  /// True while the particle with this tag exists.
  bool contains(Tag t) const {
    return t >= 0 && t < static_cast<Tag>(rtag.size()) && rtag[static_cast<std::size_t>(t)] >= 0;
  }

 private:
  std::vector<std::shared_ptr<void>> retired_;  ///< buffers a stale numpy view may still reach
};

/// The field table: calls f(info, p.array...) for each of the 14 per-particle arrays, in one
/// fixed order, over one or several states at once (f(info, a.pos, b.pos) for two). Every
/// operation on "all the arrays" goes through here, so a new array is one line.
template <class F, class... P>
void visit_fields(F&& f, P&... p) {
  f(FieldInfo{"positions", "m", true, "(N, 2) m, centre positions"}, p.pos...);
  f(FieldInfo{"velocities", "m/s", true, "(N, 2) m/s, velocities at t - dt/2"}, p.vel...);
  f(FieldInfo{"forces", "N", false, "(N, 2) N, resultant forces at t"}, p.force...);
  f(FieldInfo{"rotations", "rad", true, "(N,) rad, rotation angles"}, p.rot...);
  f(FieldInfo{"spins", "rad/s", true, "(N,) rad/s, angular velocities at t - dt/2"}, p.spin...);
  f(FieldInfo{"moments", "N m", false, "(N,) N m, resultant moments at t"}, p.moment...);
  f(FieldInfo{"radii", "m", false, "(N,) m, radii (set_radii changes them)"}, p.radius...);
  f(FieldInfo{"densities", "kg/m^3", false, "(N,) kg/m^3, densities (set_density)"}, p.density...);
  f(FieldInfo{"masses", "kg", false, "(N,) kg, masses"}, p.mass...);
  f(FieldInfo{"inertias", "kg m^2", false, "(N,) kg m^2, moments of inertia"}, p.inertia...);
  f(FieldInfo{"tags", "", false, "(N,) int64, stable particle tags"}, p.tag...);
  f(FieldInfo{"grains", "", true, "(N,) int32, grain id, -1 for none"}, p.grain...);
  f(FieldInfo{"minerals", "", true, "(N,) int32, mineral id, -1 for none"}, p.mineral...);
  f(FieldInfo{"fixity", "", false, "(N,) uint8, bits 1: fix vx, 2: fix vy, 4: fix spin"},
    p.fixity...);
}

}  // namespace gbm
