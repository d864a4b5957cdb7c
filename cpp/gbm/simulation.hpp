// The facade of the engine: a Model (parameters), a State (everything a step reads and writes)
// and a Workspace (scratch), and the step as a short list of phases (simulation_run.cpp). No
// allocation inside a step except at a neighbour-list rebuild (vectors keep their capacity, so
// steady runs do not allocate).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"

namespace gbm {

namespace io {
struct FileContents;
}

class Simulation {
 public:
  Model model;  ///< parameters: change them through the setters (they validate)
  State state;  ///< particles, walls, link tables, energies, clock

  /// Advance n steps. Throws SimulationError (state of the last good step kept) on a non-finite
  /// state or an unstable user timestep.
  void run(std::int64_t n_steps);

  /// Set the timestep: 0 selects automatic (safety × limit, updated at every list rebuild); a value
  /// above the current stability limit is refused with both numbers in the message.
  void set_timestep(Real dt);
  /// Timestep of the next step (s).
  Real timestep();
  /// Current stability limit 2/ω_max bound (s); +∞ when nothing is in contact range.
  Real stability_limit();
  /// (3N) the Gershgorin rows of the current springs as if every disc had unit mass (N/m; DOFs x,
  /// y, θ per particle, θ weighed in radii, 0 for a fixed DOF): disc k alone would be stable
  /// below 2√(m_k / max of its rows). Density scaling reads it (gbmpp.engine.density_scaling).
  std::vector<Real> unit_mass_stiffness();

  void set_num_threads(int n);
  int num_threads() const { return threads_; }

  /// Marks forces stale (the caller changed the state); the next run recomputes them first.
  void invalidate_forces() { state.clock.forces_valid = false; }
  /// Marks the neighbour lists stale too (particles or walls added or removed).
  void invalidate_lists() {
    state.clock.lists_valid = false;
    state.clock.forces_valid = false;
  }

  // ---- particles (simulation.cpp); InputError names the field, the value and what is allowed
  Tag add_discs(const Vec2Array& positions, const RealArray& radii, const RealArray& densities);
  /// Remove the particles whose flag is non-zero (N flags).
  void remove_particles(const std::vector<std::uint8_t>& flags);
  /// New radii (N, m, each finite and > 0); masses and inertias follow.
  void set_radii(const RealArray& radii);
  /// New densities (N, kg/m³, each finite and > 0); masses and inertias follow.
  void set_densities(const RealArray& densities);
  /// Fixity bits (Fixity, 0..7) of the given rows (IndexError for a row out of range).
  void set_fixity(const std::vector<std::int64_t>& rows, int flags);

  // ---- walls (simulation.cpp); a wall index out of range is an IndexError
  int add_wall(const Vec2& point, const Vec2& normal, const Vec2& velocity, Real fric);
  /// Remove every wall (e.g. the genesis vessel).
  void clear_walls();
  void set_wall_velocity(int wall, const Vec2& velocity);
  void set_wall_point(int wall, const Vec2& point);
  /// Servo control of a wall (gbm::Wall documents the law); off: the wall stops.
  void set_wall_servo(int wall, bool on, Real force, Real vmax, Real gain);
  const Wall& wall(int index) const;

  // ---- parameters (simulation.cpp)
  void set_linear(const LinearParams& p);
  void set_damping(Real alpha);
  void set_gravity(const Vec2& g);
  void set_thickness(Real t);
  void set_skin(Real s);
  void set_safety(Real s);
  void set_track_energy(bool on) { model.track_energy = on; }

  // ---- links (simulation.cpp; gbm/links/install.hpp documents them)
  void add_parallel_bonds(const std::vector<Tag>& a, const std::vector<Tag>& b,
                          const std::vector<BondParams>& params, const std::vector<Real>& rmul);
  void add_smooth_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                         const std::vector<JointParams>& params, const std::vector<Real>& rmul,
                         const std::vector<Vec2>& normal, const std::vector<std::uint8_t>& bonded);
  void add_flat_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                       const std::vector<FlatJointParams>& params,
                       const std::vector<std::int32_t>& n_elements, const std::vector<Real>& rmul,
                       const std::vector<Real>& gap0, const std::vector<std::uint8_t>& bonded);
  void pairs_within_gap(Real gap, std::vector<Tag>& a, std::vector<Tag>& b) const;

  /// Checkpoint (gbm/io/checkpoint.hpp): every array and counter the next step depends on, as
  /// named datasets under `prefix`. Restoring it into any Simulation continues bit for bit:
  /// 2N steps equal N steps, save, load, N steps.
  void save_state(io::FileContents& out, const std::string& prefix) const;
  /// Replace the whole state by one written by save_state (or by gbmpp 0.1.0). A damaged file
  /// leaves this Simulation as it was. The thread count is not part of the state (results do
  /// not depend on it).
  void load_state(const io::FileContents& in, const std::string& prefix);

  /// Reorder the particle rows along a Morton (Z-order) curve of cells of one largest
  /// diameter, so that neighbours sit close in memory (the contact, bond and gather loops then
  /// hit the cache; bench/RESULTS.md has the speed-ups). Tags are unchanged and contact
  /// history, bonds and joints follow them; rows change, so take views again. The order
  /// depends on the positions only: deterministic for any thread count.
  void sort_spatially();

  /// Minimise towards a static equilibrium with FIRE (gbm/integrate/fire.hpp) at the current
  /// timestep, local damping off while it runs (restored afterwards): steps until
  /// force_ratio() < force_ratio_tol at a check (every check_every steps) or max_steps.
  /// Returns the steps taken. The FIRE state starts afresh at each call. FIRE's removal of
  /// kinetic energy is not in energy() (gbm/integrate/fire.hpp).
  std::int64_t minimize(Real force_ratio_tol, std::int64_t max_steps, std::int64_t check_every);

  /// Make the lists and forces current without stepping (for inspection).
  void refresh();

  /// Equilibrium measure (PFC "ratio-average"): mean |unbalanced force| over free particles
  /// divided by the mean |force| of the active contacts, bonds and joints; 0 with no load.
  Real force_ratio() const;

  const ParticleState& particles() const { return state.particles; }
  const std::vector<Wall>& walls() const { return state.walls; }
  const ContactTable& contacts() const { return state.contacts; }
  const WallContactTable& wall_contacts() const { return state.wall_contacts; }
  const BondTable& bonds() const { return state.bonds; }
  const JointTable& joints() const { return state.joints; }
  const FlatJointTable& flat_joints() const { return state.flat_joints; }
  const std::vector<CrackEvent>& cracks() const { return state.cracks; }
  const Energy& energy() const { return state.energy; }
  std::int64_t step() const { return state.clock.step; }
  Real time() const { return state.clock.time; }
  std::int64_t n_rebuilds() const { return state.clock.n_rebuilds; }
  Real skin() const;
  /// Rebuilds at which a fixed user timestep was above the new stability limit (flag, not error).
  std::int64_t timestep_exceedances() const { return state.clock.timestep_exceedances; }
  Real max_timestep_ratio() const { return state.clock.max_timestep_ratio; }

 private:
  // the phases of a step (simulation_run.cpp)
  void prepare();
  bool start_stepping();  // prepare and check the timestep; true when a wall has a servo
  void step_once(bool servos, Real dt);  // one step of dt ≤ the engine's timestep
  void rebuild();
  void compute_forces(Real dt);
  bool needs_rebuild() const;
  void check_linear_params() const;
  Real max_displacement_since_build() const;
  Real nominal_limit() const;
  Wall& wall_at(int index);

  Workspace work_;
  int threads_ = 1;
};

}  // namespace gbm
