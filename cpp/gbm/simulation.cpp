// The facade's mutators and queries: every rule on an input lives here or in the core type it
// changes, and its error names the field, the value and what is allowed.
#include "gbm/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gbm/core/errors.hpp"
#include "gbm/core/morton.hpp"
#include "gbm/io/checkpoint.hpp"
#include "gbm/links/install.hpp"

namespace gbm {

// ---------------------------------------------------------------- particles

Tag Simulation::add_discs(const Vec2Array& positions, const RealArray& radii,
                          const RealArray& densities) {
  const Tag first = state.particles.add_discs(positions, radii, densities, model.thickness);
  invalidate_lists();
  return first;
}

void Simulation::remove_particles(const std::vector<std::uint8_t>& flags) {
  state.particles.remove(flags);
  invalidate_lists();
}

namespace {
/// Per-disc values `name` (N of them), each finite and > 0.
void require_per_disc(const char* name, const RealArray& v, Index n) {
  if (v.size() != n) fail_input(name, " must have shape (", n, ",)");
  for (Index k = 0; k < n; ++k)
    if (!(v[k] > 0.0) || !std::isfinite(v[k]))
      fail_input(name, "[", k, "] = ", v[k], " is not allowed: it must be finite and > 0");
}
}  // namespace

void Simulation::set_radii(const RealArray& radii) {
  ParticleState& p = state.particles;
  require_per_disc("radius", radii, p.size());
  ParticleState::check_masses(radii, p.density, model.thickness);
  p.radius = radii;
  p.update_mass(model.thickness);
  invalidate_lists();
}

void Simulation::set_densities(const RealArray& densities) {
  ParticleState& p = state.particles;
  require_per_disc("density", densities, p.size());
  ParticleState::check_masses(p.radius, densities, model.thickness);
  p.density = densities;
  p.update_mass(model.thickness);
  invalidate_lists();
}

void Simulation::set_fixity(const std::vector<std::int64_t>& rows, int flags) {
  if (flags < 0 || flags > 7)
    fail_input("fixity flags = ", flags, " is not allowed: bits 1, 2, 4 (0..7)");
  ParticleState& p = state.particles;
  for (const std::int64_t r : rows)
    if (r < 0 || r >= p.size())
      throw std::out_of_range(concat("particle row ", r, " is out of range 0..", p.size() - 1));
  for (const std::int64_t r : rows) p.fixity[r] = static_cast<std::uint8_t>(flags);
  invalidate_lists();
}

// ---------------------------------------------------------------- walls

int Simulation::add_wall(const Vec2& point, const Vec2& normal, const Vec2& velocity, Real fric) {
  require_finite("wall point x", point.x());
  require_finite("wall point y", point.y());
  require_finite("wall velocity x", velocity.x());
  require_finite("wall velocity y", velocity.y());
  require_non_negative("wall fric", fric);
  Vec2 unit;
  if (!unit_direction(normal, unit))
    fail_input("wall normal = (", normal.x(), ", ", normal.y(),
               ") is not allowed: it must be a finite, non-zero vector");
  if (state.walls.size() >= 65535) fail_input("too many walls: at most 65535");
  Wall w;
  w.point = point;
  w.normal = unit;
  w.velocity = velocity;
  w.fric = fric;
  state.walls.push_back(w);
  invalidate_lists();
  return static_cast<int>(state.walls.size()) - 1;
}

void Simulation::clear_walls() {
  state.walls.clear();
  invalidate_lists();
}

const Wall& Simulation::wall(int index) const {
  if (index < 0 || index >= static_cast<int>(state.walls.size()))
    throw std::out_of_range(concat("wall index ", index, " is out of range: the simulation has ",
                                   state.walls.size(), " walls"));
  return state.walls[index];
}

Wall& Simulation::wall_at(int index) { return const_cast<Wall&>(wall(index)); }

void Simulation::set_wall_velocity(int index, const Vec2& velocity) {
  require_finite("wall velocity x", velocity.x());
  require_finite("wall velocity y", velocity.y());
  wall_at(index).velocity = velocity;
}

void Simulation::set_wall_point(int index, const Vec2& point) {
  require_finite("wall point x", point.x());
  require_finite("wall point y", point.y());
  wall_at(index).point = point;
  invalidate_lists();
}

void Simulation::set_wall_servo(int index, bool on, Real force, Real vmax, Real gain) {
  Wall& w = wall_at(index);
  if (on) {
    require_finite("servo force", force);
    require_positive("servo vmax", vmax);
    if (!(gain > 0.0 && gain < 1.0))
      fail_input("servo gain = ", gain, " is not allowed: it must lie in (0, 1)");
  }
  w.servo = on;
  w.servo_force = force;
  w.servo_vmax = vmax;
  w.servo_gain = gain;
  if (!on) w.velocity.setZero();
}

// ---------------------------------------------------------------- parameters

void Simulation::set_linear(const LinearParams& p) {
  check_linear(p);
  model.linear = p;
  invalidate_lists();
}

void Simulation::set_damping(Real alpha) {
  check_damping(alpha);
  model.damping = alpha;
}

void Simulation::set_gravity(const Vec2& g) {
  require_finite("gravity x", g.x());
  require_finite("gravity y", g.y());
  model.gravity = g;
  invalidate_forces();
}

void Simulation::set_thickness(Real t) {
  require_positive("thickness", t);
  ParticleState::check_masses(state.particles.radius, state.particles.density, t);
  model.thickness = t;
  state.particles.update_mass(t);
  invalidate_lists();
}

void Simulation::set_skin(Real s) {
  require_non_negative("skin", s);
  model.skin = s;
  invalidate_lists();
}

void Simulation::set_safety(Real s) {
  check_safety(s);
  model.safety = s;
  invalidate_lists();
}

void Simulation::set_num_threads(int n) {
  if (n < 1) fail_input("threads = ", n, " is not allowed: it must be >= 1");
  threads_ = n;
}

Real Simulation::skin() const {
  if (model.skin > 0.0) return model.skin;
  return state.particles.size() > 0 ? 0.2 * state.particles.radius.minCoeff() : 0.0;
}

// ---------------------------------------------------------------- links and files

void Simulation::add_parallel_bonds(const std::vector<Tag>& a, const std::vector<Tag>& b,
                                    const std::vector<BondParams>& params,
                                    const std::vector<Real>& rmul) {
  install_parallel_bonds(model, state, a, b, params, rmul);
  invalidate_lists();
}

void Simulation::add_smooth_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                                   const std::vector<JointParams>& params,
                                   const std::vector<Real>& rmul, const std::vector<Vec2>& normal,
                                   const std::vector<std::uint8_t>& bonded) {
  install_smooth_joints(model, state, a, b, params, rmul, normal, bonded);
  invalidate_lists();
}

void Simulation::add_flat_joints(const std::vector<Tag>& a, const std::vector<Tag>& b,
                                 const std::vector<FlatJointParams>& params,
                                 const std::vector<std::int32_t>& n_elements,
                                 const std::vector<Real>& rmul, const std::vector<Real>& gap0,
                                 const std::vector<std::uint8_t>& bonded) {
  install_flat_joints(model, state, a, b, params, n_elements, rmul, gap0, bonded);
  invalidate_lists();
}

void Simulation::pairs_within_gap(Real gap, std::vector<Tag>& a, std::vector<Tag>& b) const {
  gbm::pairs_within_gap(state, gap, a, b);
}

void Simulation::save_state(io::FileContents& out, const std::string& prefix) const {
  io::save_state(model, state, out, prefix);
}

void Simulation::load_state(const io::FileContents& in, const std::string& prefix) {
  io::load_state(in, prefix, model, state);
}

void Simulation::sort_spatially() {
  if (state.particles.size() < 2) return;
  const std::vector<Index> order = morton_order(state.particles);
  if (order.empty()) return;
  state.particles.permute(order);
  invalidate_lists();  // contacts are rebuilt from tags, with their shear history
}

Real Simulation::force_ratio() const {
  const ParticleState& P = state.particles;
  Real unbalanced = 0.0;
  Index n_free = 0;
  for (Index k = 0; k < P.size(); ++k) {
    if ((P.fixity[k] & (kFixVx | kFixVy)) == (kFixVx | kFixVy)) continue;
    unbalanced += std::hypot(P.force(k, 0), P.force(k, 1));
    ++n_free;
  }
  Real load = 0.0;
  Index n_load = 0;
  const auto add = [&load, &n_load](const std::vector<Real>& fx, const std::vector<Real>& fy) {
    for (std::size_t c = 0; c < fx.size(); ++c) {
      const Real f = std::hypot(fx[c], fy[c]);
      if (f > 0.0) {
        load += f;
        ++n_load;
      }
    }
  };
  add(state.contacts.fx, state.contacts.fy);
  add(state.bonds.fx, state.bonds.fy);
  add(state.joints.fx, state.joints.fy);
  add(state.flat_joints.fx, state.flat_joints.fy);
  add(state.wall_contacts.fx, state.wall_contacts.fy);
  if (n_free == 0 || n_load == 0) return 0.0;
  return (unbalanced / n_free) / (load / n_load);
}

}  // namespace gbm
