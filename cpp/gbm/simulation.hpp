// The step loop: integrate, detect, compute forces. No allocation inside a step except at a
// neighbour-list rebuild (vectors keep their capacity, so steady runs do not allocate).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gbm/bonds/bond_table.hpp"
#include "gbm/contacts/neighbor_list.hpp"
#include "gbm/core/cracks.hpp"
#include "gbm/core/model.hpp"
#include "gbm/core/state.hpp"
#include "gbm/integrate/timestep.hpp"
#include "gbm/joints/joint_table.hpp"
#include "gbm/walls/wall.hpp"

namespace gbm {

namespace io {
struct FileContents;
}

/// Family 1: linear frictional contacts between discs, one row per Verlet candidate pair.
/// Frame per contact: n̂ from particle i to particle j, t̂ = ẑ × n̂.
struct ContactTable {
  std::vector<Index> i, j;         ///< (C) particle rows, i < j
  std::vector<std::uint64_t> key;  ///< (C) pair_key(tag_i, tag_j): history survives rebuilds
  std::vector<Real> kn, ks, mu;    ///< (C) N/m, N/m, –
  std::vector<Real> fn;            ///< (C) N, normal force at t, compression positive
  std::vector<Real> fs;            ///< (C) N, shear force at t along t̂ (the history)
  std::vector<Real> fx, fy;        ///< (C) N, force on particle j (particle i gets the opposite)
  std::vector<Real> mi, mj;        ///< (C) N·m, moment on particles i and j
  std::vector<Index> adj_start;    ///< (N + 1) CSR offsets into adj
  std::vector<Index> adj;          ///< (2C) entries 2c + side (side 0: i, 1: j), ascending c
  Index size() const { return static_cast<Index>(i.size()); }
};

/// Disc–wall linear contacts, one row per candidate (particle, wall).
struct WallContactTable {
  std::vector<Index> p;            ///< (W) particle row
  std::vector<int> w;              ///< (W) wall index
  std::vector<std::uint64_t> key;  ///< (W) (tag << 16) | wall
  std::vector<Real> kn, ks, mu;    ///< (W)
  std::vector<Real> fn, fs;        ///< (W) N; frame n̂ from particle to wall, t̂ = ẑ × n̂
  std::vector<Real> fx, fy, m;     ///< (W) force (N) and moment (N·m) on the particle
  Index size() const { return static_cast<Index>(p.size()); }
};

/// Energy bookkeeping (J). kinetic and strain refer to the time of the last velocity update;
/// the others are totals since the start. Balance: kinetic + strain + dissipated_* − work_* ≈
/// const.
struct Energy {
  Real kinetic = 0.0;              ///< translational + rotational, time-centred velocities
  Real strain = 0.0;               ///< stored in contact springs (linear contacts and walls)
  Real strain_bond = 0.0;          ///< stored in intact parallel bonds
  Real strain_joint = 0.0;         ///< stored in smooth joints
  Real work_boundary = 0.0;        ///< done on the particles by walls and prescribed velocities
  Real work_body = 0.0;            ///< done by gravity
  Real dissipated_damping = 0.0;   ///< removed by local damping
  Real dissipated_friction = 0.0;  ///< Coulomb slip of contacts and joints (and springs reset on
                                   ///< separation), net of the energy joints store by dilation
  Real dissipated_bond = 0.0;      ///< strain energy lost when parallel or joint bonds failed
};

class Simulation {
 public:
  Model model;
  ParticleState particles;
  std::vector<Wall> walls;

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

  void set_num_threads(int n);
  int num_threads() const { return threads_; }

  /// Marks forces stale (the caller changed the state); the next run recomputes them first.
  void invalidate_forces() { forces_valid_ = false; }
  /// Marks the neighbour lists stale too (particles or walls added or removed).
  void invalidate_lists() {
    lists_valid_ = false;
    forces_valid_ = false;
  }

  /// Validating mutators (InputError names the field).
  Tag add_discs(const Vec2Array& positions, const RealArray& radii, const RealArray& densities);
  int add_wall(const Vec2& point, const Vec2& normal, const Vec2& velocity, Real fric);
  /// Remove every wall (e.g. the genesis vessel).
  void clear_walls();
  void set_linear(const LinearParams& p);
  void set_damping(Real alpha);
  void set_gravity(const Vec2& g);
  void set_thickness(Real t);
  void set_skin(Real s);
  void set_safety(Real s);

  /// Install parallel bonds between tag pairs (validated first: nothing half-installed). rmul is
  /// pb_rmul per bond. Bonds start unloaded at the current geometry.
  void add_parallel_bonds(const std::vector<Tag>& a, const std::vector<Tag>& b,
                          const std::vector<BondParams>& params, const std::vector<Real>& rmul);
  /// Tag pairs (a < b) whose gap d − R_a − R_b is below `gap` (m) and that have no intact bond
  /// and no joint yet: candidates for bonding.
  void pairs_within_gap(Real gap, std::vector<Tag>& a, std::vector<Tag>& b);

  /// Install smooth joints between tag pairs (validated first: nothing half-installed). normal:
  /// the joint normal n̂_j per joint (normalised here, and flipped if needed so that it points
  /// from the first particle's side to the second's); bonded: 1 for a bonded joint (sj_state 3),
  /// 0 for an unbonded one. Joints start unloaded; their pairs never get a linear contact.
  void add_smooth_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                         const std::vector<JointParams>& params, const std::vector<Real>& rmul,
                         const std::vector<Vec2>& normal, const std::vector<std::uint8_t>& bonded);

  /// Checkpoint: every array and counter the next step depends on, as datasets named
  /// `prefix` + "particles/pos" and so on (scratch buffers excluded). Restoring it into any
  /// Simulation continues bit for bit: 2N steps equal N steps, save, load, N steps.
  void save_state(io::FileContents& out, const std::string& prefix) const;
  /// Replace the whole state by one written by save_state. Shapes and indices are checked
  /// first (InputError naming the dataset): a damaged checkpoint leaves this Simulation as it
  /// was. The thread count is not part of the state (results do not depend on it).
  void load_state(const io::FileContents& in, const std::string& prefix);

  /// Reorder the particle rows along a Morton (Z-order) curve of cells of one largest
  /// diameter, so that neighbours sit close in memory (the contact, bond and gather loops then
  /// hit the cache: 1.5× faster at 10k discs, 2.8× at 90k, measured). Tags are unchanged and
  /// contact history, bonds and joints follow them; rows change, so take views again. The
  /// order depends on the positions only: deterministic for any thread count.
  void sort_spatially();

  /// Make the lists and forces current without stepping (for inspection).
  void refresh();

  /// Equilibrium measure (PFC "ratio-average"): mean |unbalanced force| over free particles
  /// divided by the mean |force| of the active contacts, bonds and joints; 0 with no load.
  Real force_ratio() const;

  const ContactTable& contacts() const { return contacts_; }
  const WallContactTable& wall_contacts() const { return wall_contacts_; }
  const BondTable& bonds() const { return bonds_; }
  const JointTable& joints() const { return joints_; }
  const std::vector<CrackEvent>& cracks() const { return cracks_; }
  const Energy& energy() const { return energy_; }
  std::int64_t step() const { return step_; }
  Real time() const { return time_; }
  std::int64_t n_rebuilds() const { return n_rebuilds_; }
  Real skin() const;
  /// Rebuilds at which a fixed user timestep was above the new stability limit (flag, not error).
  std::int64_t timestep_exceedances() const { return timestep_exceedances_; }
  Real max_timestep_ratio() const { return max_timestep_ratio_; }

 private:
  void prepare();
  void rebuild();
  void compute_forces(Real dt);
  void integrate(Real dt);
  void update_servos(Real dt);
  void check_linear_params() const;
  Real max_displacement_since_build() const;
  Real nominal_limit() const;

  /// Bond loop; returns how many bonds failed in it.
  Index compute_bond_forces(Real dt, bool track, Real& strain, Real& broken);
  void log_fresh_breaks();
  void refresh_bonds(Index n);

  /// Joint loop; returns how many joint bonds failed in it. Adds strain, slip and failure energy.
  Index compute_joint_forces(Real dt, bool track, Real& strain, Real& slip, Real& broken);
  void log_fresh_joint_breaks();
  void refresh_joints(Index n);
  /// Drop the candidate pairs of the contact list that are smooth-joint pairs.
  void exclude_joint_pairs();

  ContactTable contacts_;
  BondTable bonds_;
  JointTable joints_;
  std::vector<CrackEvent> cracks_;
  std::vector<std::uint8_t> keep_;  // scratch for compaction
  WallContactTable wall_contacts_;
  CellGrid grid_;
  StiffnessBound bound_;
  Vec2Array pos_at_build_;
  std::vector<std::pair<std::uint64_t, Real>> history_;      // sorted (key, fs) at rebuild
  std::vector<Real> chunk_a_, chunk_b_, chunk_c_, chunk_d_;  // deterministic partial sums
  Energy energy_;
  Real strain_pending_ = 0.0;  // strain energy of the last force evaluation
  Real strain_bond_pending_ = 0.0;
  Real strain_joint_pending_ = 0.0;
  std::vector<Real> chunk_e_, chunk_f_, chunk_g_, chunk_h_, chunk_i_;
  Real dt_ = 0.0;        // timestep in use
  Real dt_prev_ = 0.0;   // timestep of the previous drift (0 before the first step)
  Real dt_limit_ = 0.0;  // stability limit at the last rebuild
  Real max_disp_ = 0.0;  // max particle displacement since build (updated while stepping)
  std::int64_t step_ = 0;
  Real time_ = 0.0;
  std::int64_t n_rebuilds_ = 0;
  std::int64_t timestep_exceedances_ = 0;
  Real max_timestep_ratio_ = 0.0;
  bool lists_valid_ = false;
  bool forces_valid_ = false;
  int threads_ = 1;
};

}  // namespace gbm
