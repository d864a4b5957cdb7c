// SoA particle state (MuJoCo "data"): everything that changes during a run, no parameters.
#pragma once

#include <vector>

#include "gbm/core/types.hpp"

namespace gbm {

/// Bit flags of ParticleState::fixity. A fixed component keeps its velocity; forces do not act on
/// it.
enum Fixity : std::uint8_t { kFixVx = 1, kFixVy = 2, kFixSpin = 4 };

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
  void set_size(Index n) { resize(n); }

  /// True while the particle with this tag exists.
  bool contains(Tag t) const {
    return t >= 0 && t < static_cast<Tag>(rtag.size()) && rtag[static_cast<std::size_t>(t)] >= 0;
  }

 private:
  void resize(Index n);
  std::vector<Vec2Array> retired_vec2_;
  std::vector<RealArray> retired_real_;
  std::vector<TagArray> retired_tag_;
  std::vector<IntArray> retired_int_;
  std::vector<FlagArray> retired_flag_;
};

}  // namespace gbm
