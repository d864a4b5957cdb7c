#include "gbm/core/state.hpp"

#include <cmath>

#include "gbm/core/errors.hpp"

namespace gbm {

namespace {
constexpr Real kPi = 3.14159265358979323846;
}  // namespace

void ParticleState::set_size(Index n) {
  visit_fields(
      [this, n](const FieldInfo&, auto& a) {
        using Array = std::decay_t<decltype(a)>;
        const Index keep = std::min<Index>(n, static_cast<Index>(a.rows()));
        Array fresh(n, a.cols());
        fresh.topRows(keep) = a.topRows(keep);
        if (views_exported) retired_.push_back(std::make_shared<Array>(std::move(a)));
        a = std::move(fresh);
      },
      *this);
}

Tag ParticleState::add_discs(const Vec2Array& positions, const RealArray& radii,
                             const RealArray& densities, Real thickness) {
  const Index m = static_cast<Index>(radii.size());
  if (positions.rows() != m || densities.size() != m)
    fail_input("positions (", positions.rows(), " rows), radius (", radii.size(), ") and density (",
               densities.size(), ") must have the same length");
  for (Index k = 0; k < m; ++k) {
    if (!std::isfinite(positions(k, 0)) || !std::isfinite(positions(k, 1)))
      fail_input("position[", k, "] = (", positions(k, 0), ", ", positions(k, 1),
                 ") is not allowed: coordinates must be finite");
    if (!(radii[k] > 0.0) || !std::isfinite(radii[k]))
      fail_input("radius[", k, "] = ", radii[k], " is not allowed: it must be finite and > 0");
    if (!(densities[k] > 0.0) || !std::isfinite(densities[k]))
      fail_input("density[", k, "] = ", densities[k], " is not allowed: it must be finite and > 0");
  }
  check_masses(radii, densities, thickness);
  if (next_tag + m >= (Tag{1} << 31)) fail_input("too many particles: tags are limited to 2^31");
  const Index n0 = size();
  set_size(n0 + m);
  const Tag first = next_tag;
  for (Index k = 0; k < m; ++k) {
    const Index r = n0 + k;
    pos.row(r) = positions.row(k);
    vel.row(r).setZero();
    force.row(r).setZero();
    rot[r] = spin[r] = moment[r] = 0.0;
    radius[r] = radii[k];
    density[r] = densities[k];
    tag[r] = next_tag;
    grain[r] = -1;
    mineral[r] = -1;
    fixity[r] = 0;
    rtag.push_back(r);
    ++next_tag;
  }
  update_mass(thickness);
  return first;
}

void ParticleState::check_masses(const RealArray& radii, const RealArray& densities,
                                 Real thickness) {
  for (Index k = 0; k < static_cast<Index>(radii.size()); ++k) {
    const Real r = radii[k], m = densities[k] * kPi * r * r * thickness, i = 0.5 * m * r * r;
    if (!(m > 0.0) || !std::isfinite(m) || !(i > 0.0) || !std::isfinite(i))
      fail_input("radius[", k, "] = ", r, " m with density ", densities[k],
                 " kg/m^3 and thickness ", thickness, " m is not allowed: its mass ", m,
                 " kg and inertia ", i, " kg m^2 must be finite and > 0 in double precision");
  }
}

void ParticleState::update_mass(Real thickness) {
  for (Index r = 0; r < size(); ++r) {
    mass[r] = density[r] * kPi * radius[r] * radius[r] * thickness;
    inertia[r] = 0.5 * mass[r] * radius[r] * radius[r];
  }
}

void ParticleState::remove(const std::vector<std::uint8_t>& remove_flag) {
  if (static_cast<Index>(remove_flag.size()) != size())
    fail_input("remove mask has length ", remove_flag.size(), ", expected ", size());
  Index w = 0;
  for (Index r = 0; r < size(); ++r) {
    if (remove_flag[r]) {
      rtag[tag[r]] = -1;
      continue;
    }
    if (w != r) visit_fields([w, r](const FieldInfo&, auto& a) { a.row(w) = a.row(r); }, *this);
    rtag[tag[w]] = w;
    ++w;
  }
  set_size(w);
}

void ParticleState::permute(const std::vector<Index>& order) {
  const Index n = size();
  if (static_cast<Index>(order.size()) != n)
    fail_input("permutation has length ", order.size(), ", expected ", n);
  // in place through a copy: the buffers (and any numpy views of them) stay where they are
  visit_fields(
      [&order, n](const FieldInfo&, auto& a) {
        const auto old = a;
        for (Index r = 0; r < n; ++r) a.row(r) = old.row(order[r]);
      },
      *this);
  for (Index r = 0; r < n; ++r) rtag[tag[r]] = r;
}

Index ParticleState::index_of(Tag t) const {
  if (t < 0 || t >= static_cast<Tag>(rtag.size()) || rtag[t] < 0)
    fail_input("tag ", t, " does not name a particle (valid tags are 0..", next_tag - 1,
               ", removed ones excluded)");
  return rtag[t];
}

}  // namespace gbm
