// The step as phases: servos, integrate, rebuild when needed, forces. Each phase is a free
// function over (Model, State, Workspace) in its own file; this one orders them, picks the
// timestep and keeps the checks that stop a run.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "gbm/core/errors.hpp"
#include "gbm/forces/forces.hpp"
#include "gbm/integrate/fire.hpp"
#include "gbm/integrate/verlet.hpp"
#include "gbm/lists/rebuild.hpp"
#include "gbm/simulation.hpp"

namespace gbm {

namespace {
// A fixed timestep above this multiple of the limit stops the run. The bound is a lower bound
// of the critical timestep, but how much lower depends on the contacts (docs/theory.md,
// "Timestep"), so any excess stops the run (the state of the last good step kept) rather than
// risk garbage.
constexpr Real kHardTimestepRatio = 1.0;
}  // namespace

void Simulation::run(std::int64_t n_steps) {
  if (n_steps < 0) fail_input("n_steps = ", n_steps, " is not allowed: it must be >= 0");
  const bool servos = start_stepping();
  for (std::int64_t s = 0; s < n_steps; ++s) step_once(servos, state.clock.dt);
}

std::int64_t Simulation::minimize(Real force_ratio_tol, std::int64_t max_steps,
                                  std::int64_t check_every) {
  if (!(force_ratio_tol > 0.0) || !std::isfinite(force_ratio_tol))
    fail_input("force_ratio_tol = ", force_ratio_tol,
               " is not allowed: it must be a finite number > 0");
  if (max_steps < 0) fail_input("max_steps = ", max_steps, " is not allowed: it must be >= 0");
  if (check_every < 1)
    fail_input("check_every = ", check_every, " is not allowed: it must be >= 1");
  const bool servos = start_stepping();
  // FIRE replaces local damping for the minimisation (both would remove the same energy twice);
  // the damping comes back however the loop ends
  struct RestoreDamping {
    Model& m;
    Real alpha;
    ~RestoreDamping() { m.damping = alpha; }
  } restore{model, model.damping};
  model.damping = 0.0;
  FireControl fire;
  std::int64_t done = 0;
  while (done < max_steps) {
    step_once(servos, fire.dt_factor * state.clock.dt);
    fire_update(state.particles, work_, fire, threads_);
    ++done;
    if (done % check_every == 0 && force_ratio() < force_ratio_tol) break;
  }
  return done;
}

bool Simulation::start_stepping() {
  if (state.particles.size() == 0) fail_input("the simulation has no particles: add discs first");
  prepare();
  const Clock& clock = state.clock;
  if (!(clock.dt > 0.0) || !std::isfinite(clock.dt))
    throw SimulationError(concat("the timestep is ", clock.dt,
                                 " s: the masses or stiffnesses are out of the range double "
                                 "precision resolves (check thickness, density and radii)"));
  return std::any_of(state.walls.begin(), state.walls.end(), [](const Wall& w) { return w.servo; });
}

void Simulation::step_once(bool servos, Real dt) {
  Clock& clock = state.clock;
  if (servos) update_servos(state.walls, dt);  // wall forces of time t, before they move
  integrate(model, state, work_, dt, threads_);
  ++clock.step;
  clock.time += dt;
  if (needs_rebuild()) {
    rebuild();
    if (!(clock.dt > 0.0) || !std::isfinite(clock.dt))
      throw SimulationError(concat("the timestep became ", clock.dt, " s at step ", clock.step,
                                   ": the stiffness bound over/underflowed"));
  }
  compute_forces(dt);  // the step's own dt (a rebuild may have set the next one)
}

bool Simulation::needs_rebuild() const {
  Real wall_move = 0.0;
  for (const Wall& w : state.walls) wall_move = std::max(wall_move, w.moved.norm());
  return state.clock.max_disp + wall_move > 0.5 * skin();
}

void Simulation::compute_forces(Real dt) {
  const FamilyTotals contacts = linear_contact_forces(model, state, work_, dt, threads_);
  const FamilyTotals bonds = parallel_bond_forces(model, state, work_, dt, threads_);
  const FamilyTotals joints = smooth_joint_forces(model, state, work_, dt, threads_);
  const FamilyTotals flats = flat_joint_forces(model, state, work_, dt, threads_);
  // each particle sums its contacts, bonds, joints, then flat joints, in ascending order
  const ContactTable& C = state.contacts;
  const BondTable& B = state.bonds;
  const JointTable& J = state.joints;
  const FlatJointTable& F = state.flat_joints;
  const GatherSources sources = {
      GatherSource{C.adj_start.data(), C.adj.data(), C.fx.data(), C.fy.data(), C.mi.data(),
                   C.mj.data(), C.size() == 0},
      GatherSource{B.adj_start.data(), B.adj.data(), B.fx.data(), B.fy.data(), B.mi.data(),
                   B.mj.data(), B.size() == 0},
      GatherSource{J.adj_start.data(), J.adj.data(), J.fx.data(), J.fy.data(), J.mi.data(),
                   J.mj.data(), J.size() == 0},
      GatherSource{F.adj_start.data(), F.adj.data(), F.fx.data(), F.fy.data(), F.mi.data(),
                   F.mj.data(), F.size() == 0}};
  Index bad = gather_forces(model, state.particles, sources, threads_);
  const FamilyTotals walls = wall_forces(model, state, dt);

  Clock& clock = state.clock;
  if (model.track_energy) {
    clock.strain_pending = contacts.strain + walls.strain;
    state.energy.dissipated_friction +=
        contacts.dissipated + walls.dissipated + joints.dissipated + flats.dissipated;
    clock.strain_bond_pending = bonds.strain;
    clock.strain_joint_pending = joints.strain + flats.strain;
  }
  // always: a failure is rare and never repeated
  state.energy.dissipated_bond += bonds.released + joints.released + flats.released;
  if (bonds.failed > 0) log_bond_cracks(state);
  if (joints.failed > 0) log_joint_cracks(state);
  if (flats.failed > 0) log_flat_joint_cracks(state);

  // a non-finite force stops the run before it can reach the positions (walls add to the
  // resultant after the gather: their few particles are checked here)
  const ParticleState& P = state.particles;
  for (const Index k : state.wall_contacts.particle)
    if (!std::isfinite(P.force(k, 0) + P.force(k, 1) + P.moment[k])) bad = std::max(bad, k);
  if (bad >= 0) {
    clock.forces_valid = false;
    throw SimulationError(concat("non-finite force on particle tag ", P.tag[bad], " (row ", bad,
                                 ") at step ", clock.step, ": force = (", P.force(bad, 0), ", ",
                                 P.force(bad, 1), "), moment = ", P.moment[bad]));
  }
  clock.forces_valid = true;
}

void Simulation::rebuild() {
  Clock& clock = state.clock;
  const Real s = skin();
  ++clock.n_rebuilds;
  clock.dt_limit = rebuild_lists(model, state, work_, s);
  clock.lists_valid = true;
  const auto automatic = [this, &clock] {
    return std::isfinite(clock.dt_limit) ? model.safety * clock.dt_limit
                                         : model.safety * nominal_limit();
  };
  if (model.timestep > 0.0) {
    // A fixed timestep was checked when it was set. The bound moves with the contacts: an
    // excess is counted (timestep_flags) and stops the run.
    const Real ratio = model.timestep / clock.dt_limit;
    if (ratio > 1.0) {
      ++clock.timestep_exceedances;
      clock.max_timestep_ratio = std::max(clock.max_timestep_ratio, ratio);
    }
    if (ratio > kHardTimestepRatio) {
      const Real asked = model.timestep;
      model.timestep = 0.0;  // fall back to automatic so the simulation stays usable
      clock.dt = automatic();
      clock.dt_prev = 0.0;
      throw SimulationError(concat("timestep = ", asked, " s is ", ratio, " x the stability limit ",
                                   clock.dt_limit, " s (at step ", clock.step,
                                   "): use a timestep <= the limit, or 0 for automatic (",
                                   model.safety, " x limit)"));
    }
    clock.dt = model.timestep;
  } else {
    clock.dt = automatic();
    if (!std::isfinite(clock.dt)) clock.dt = 0.0;  // no particles
  }
}

void Simulation::prepare() {
  if (state.particles.size() > 0) check_linear_params();
  if (!state.clock.lists_valid) {
    rebuild();
  } else {
    Real wall_move = 0.0;
    for (const Wall& w : state.walls) wall_move = std::max(wall_move, w.moved.norm());
    if (max_displacement_since_build() + wall_move > 0.5 * skin()) rebuild();
  }
  if (!state.clock.forces_valid) compute_forces(0.0);
}

void Simulation::refresh() { prepare(); }

void Simulation::check_linear_params() const {
  const LinearParams& p = model.linear;
  const bool ok = p.deformability ? (p.emod > 0.0 && p.kratio > 0.0) : (p.kn > 0.0);
  if (!ok)
    fail_input("the linear contact model is not set: give kn (> 0) and ks, or emod and kratio");
}

Real Simulation::max_displacement_since_build() const {
  const ParticleState& P = state.particles;
  const Index n = P.size();
  if (state.pos_at_build.rows() != n) return std::numeric_limits<Real>::infinity();
  Real m2 = 0.0;
  for (Index k = 0; k < n; ++k)
    m2 = std::max(m2, (P.pos.row(k) - state.pos_at_build.row(k)).squaredNorm());
  return std::sqrt(m2);
}

// ---------------------------------------------------------------- timestep

Real Simulation::stability_limit() {
  prepare();
  return state.clock.dt_limit;
}

std::vector<Real> Simulation::unit_mass_stiffness() {
  prepare();
  StiffnessBound bound;  // its own rows: the engine's bound of the last build stays as it was
  bound.reset_unit_masses(state.particles);
  add_springs(model, state, bound);
  return bound.rows();
}

Real Simulation::timestep() {
  prepare();
  return state.clock.dt;
}

void Simulation::set_timestep(Real dt) {
  if (!(dt >= 0.0) || !std::isfinite(dt))
    fail_input("timestep = ", dt, " s is not allowed: it must be finite and >= 0 (0 = automatic)");
  model.timestep = 0.0;
  invalidate_lists();
  Clock& clock = state.clock;
  if (dt > 0.0 && state.particles.size() > 0) {
    prepare();
    if (dt > clock.dt_limit)
      fail_input("timestep = ", dt, " s is not allowed: it is above the stability limit ",
                 clock.dt_limit,
                 " s of the current contacts; use a value <= the limit, or 0 for the "
                 "automatic timestep (",
                 model.safety, " x limit = ", model.safety * clock.dt_limit, " s)");
  }
  model.timestep = dt;
  if (dt > 0.0) clock.dt = dt;
  clock.dt_prev = 0.0;  // a new timestep: the velocities count as taken at t − Δt/2
}

Real Simulation::nominal_limit() const {
  // One contact with an identical disc (or a wall): used while nothing is within contact range.
  const ParticleState& P = state.particles;
  Real lim = std::numeric_limits<Real>::infinity();
  for (Index k = 0; k < P.size(); ++k) {
    const Real r = P.radius[k];
    Real kn, ks, knw, ksw;
    linear_pair_stiffness(model.linear, model.thickness, r, r, kn, ks);
    linear_wall_stiffness(model.linear, model.thickness, knw, ksw);
    const Real kmax = std::max({2.0 * kn, (4.0 + 2.0 * std::sqrt(2.0)) * ks, knw, 4.0 * ksw});
    if (kmax > 0.0) lim = std::min(lim, 2.0 / std::sqrt(kmax / P.mass[k]));
  }
  return lim;
}

}  // namespace gbm
