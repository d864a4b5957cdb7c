#include "gbm/io/checkpoint.hpp"

#include <algorithm>
#include <limits>

#include "gbm/io/checkpoint_columns.hpp"
#include "gbm/lists/rebuild.hpp"

namespace gbm::io {

using detail::get_column;
using detail::get_rows;
using detail::put_column;
using detail::put_rows;
using detail::Reader;
using detail::Writer;

namespace {

void save_particles(Writer& w, const ParticleState& p, const Vec2Array& pos_at_build) {
  const std::size_t n = static_cast<std::size_t>(p.size());
  visit_fields(
      [&w, n](const FieldInfo& info, const auto& a) {
        using Scalar = typename std::decay_t<decltype(a)>::Scalar;
        const std::string name = std::string("particles/") + info.name;
        const std::size_t cols = static_cast<std::size_t>(a.cols());
        if constexpr (std::is_floating_point_v<Scalar>)
          w.reals(name, a.data(), n, cols);
        else
          w.ints(name, a.data(), n, cols);
      },
      p);
  w.column("particles/rtag", p.rtag);
  const std::int64_t next = p.next_tag;
  w.ints("particles/next_tag", &next, 1);
  w.reals("particles/positions_at_build", pos_at_build.data(),
          static_cast<std::size_t>(pos_at_build.rows()), 2);
}

/// Each table's columns, by its column list.
void save_tables(Writer& w, const State& s) {
  const auto table = [&w](const std::string& group) {
    return
        [&w, group](const char* name, const auto& column) { put_column(w, group + name, column); };
  };
  visit_contact_columns(table("contacts/"), s.contacts);
  visit_wall_contact_columns(table("wall_contacts/"), s.wall_contacts);
  const auto linked = [&table](const std::string& group) {
    return
        [f = table(group)](const char* name, ColumnRole, const auto& column) { f(name, column); };
  };
  visit_bond_columns(linked("bonds/"), s.bonds);
  visit_joint_columns(linked("joints/"), s.joints);
  visit_flat_joint_columns(linked("flat_joints/"), s.flat_joints);
}

/// The particles of a checkpoint, read into `p` (fresh, no views) and checked for consistency.
void read_particles(const Reader& r, ParticleState& p, Vec2Array& pos_at_build) {
  const long n = static_cast<long>(r.rows("particles/radii"));
  p.set_size(static_cast<Index>(n));
  visit_fields(
      [&r, n](const FieldInfo& info, auto& a) {
        using Scalar = typename std::decay_t<decltype(a)>::Scalar;
        const std::string name = std::string("particles/") + info.name;
        const std::size_t cols = static_cast<std::size_t>(a.cols());
        if constexpr (std::is_floating_point_v<Scalar>) {
          const std::vector<Real> v = r.reals(name, n, cols);
          std::copy(v.begin(), v.end(), a.data());
        } else {
          const std::vector<Scalar> v = r.ints<Scalar>(name, n, cols);
          std::copy(v.begin(), v.end(), a.data());
        }
      },
      p);
  p.rtag = r.ints<Index>("particles/rtag", -1);
  p.next_tag = r.ints<Tag>("particles/next_tag", 1)[0];
  const std::vector<Real> build = r.reals("particles/positions_at_build", -1, 2);
  pos_at_build.resize(static_cast<Index>(build.size() / 2), 2);
  std::copy(build.begin(), build.end(), pos_at_build.data());
  r.require_range("particles/rtag", p.rtag, -1, n);
  const std::vector<Tag> tags(p.tag.data(), p.tag.data() + n);
  r.require_range("particles/tags", tags, 0, static_cast<long>(p.rtag.size()));
  for (long k = 0; k < n; ++k)
    if (p.rtag[static_cast<std::size_t>(p.tag[k])] != k)
      fail_input("checkpoint dataset ", r.prefix(), "particles/rtag does not map tag ", p.tag[k],
                 " back to row ", k, ": the file is damaged");
  // every tag ever issued has an rtag slot: add_discs appends at next_tag
  if (p.next_tag != static_cast<Tag>(p.rtag.size()))
    fail_input("checkpoint: next tag ", p.next_tag, " does not follow the ", p.rtag.size(),
               " tags issued: the file is damaged");
}

/// The link and contact tables; rows must exist where the lists are valid (the next step uses
/// them as they are).
void read_tables(const Reader& r, State& s, long n, bool lists_valid) {
  const long row_hi = lists_valid ? n : std::numeric_limits<long>::max();
  // each table's row count is its first column's; every column must have as many
  const auto table = [&r](const std::string& group, long rows) {
    return [&r, group, rows](const char* name, auto& column) {
      get_column(r, group + name, rows, column);
    };
  };
  const auto linked = [&table](const std::string& group, long rows) {
    return
        [f = table(group, rows)](const char* name, ColumnRole, auto& column) { f(name, column); };
  };
  visit_contact_columns(table("contacts/", static_cast<long>(r.rows("contacts/i"))), s.contacts);
  visit_wall_contact_columns(
      table("wall_contacts/", static_cast<long>(r.rows("wall_contacts/particle"))),
      s.wall_contacts);
  visit_bond_columns(linked("bonds/", static_cast<long>(r.rows("bonds/tag_a"))), s.bonds);
  visit_joint_columns(linked("joints/", static_cast<long>(r.rows("joints/tag_a"))), s.joints);
  // a checkpoint written before flat joints existed holds none
  if (r.has("flat_joints/tag_a")) {
    visit_flat_joint_columns(linked("flat_joints/", static_cast<long>(r.rows("flat_joints/tag_a"))),
                             s.flat_joints);
    r.require_range("flat_joints/i", s.flat_joints.i, 0, row_hi);
    r.require_range("flat_joints/j", s.flat_joints.j, 0, row_hi);
    for (std::size_t q = 0; q < s.flat_joints.geometry.size(); ++q) {
      const std::int32_t n_el = s.flat_joints.geometry[q].n;
      if (n_el < 1 || n_el > kMaxFlatElements)
        fail_input("checkpoint flat joint ", q, " has ", n_el, " elements: the file is damaged");
    }
    s.flat_joints.sorted_keys = s.flat_joints.key;
    std::sort(s.flat_joints.sorted_keys.begin(), s.flat_joints.sorted_keys.end());
  }
  r.require_range("contacts/i", s.contacts.i, 0, row_hi);
  r.require_range("contacts/j", s.contacts.j, 0, row_hi);
  r.require_range("wall_contacts/particle", s.wall_contacts.particle, 0, row_hi);
  r.require_range("wall_contacts/wall", s.wall_contacts.wall, 0,
                  lists_valid ? static_cast<long>(s.walls.size()) : row_hi);
  r.require_range("bonds/i", s.bonds.i, 0, row_hi);
  r.require_range("bonds/j", s.bonds.j, 0, row_hi);
  r.require_range("joints/i", s.joints.i, 0, row_hi);
  r.require_range("joints/j", s.joints.j, 0, row_hi);
  s.joints.sorted_keys = s.joints.key;
  std::sort(s.joints.sorted_keys.begin(), s.joints.sorted_keys.end());
}

/// The model read from a file passes the rules its setters apply.
Model read_model(const Reader& r) {
  const Model m = get_rows<Model>(r, "model/", 1)[0];
  try {
    check_model(m);
  } catch (const InputError& e) {
    fail_input("checkpoint ", e.what());
  }
  return m;
}

/// The rows of each table as the next step reads them: CSR adjacencies (scratch cursor).
void rebuild_adjacency(State& s) {
  std::vector<Index> cursor;
  const Index n = s.particles.size();
  build_adjacency(n, s.contacts.i, s.contacts.j, s.contacts.adj_start, s.contacts.adj, cursor);
  build_adjacency(n, s.bonds.i, s.bonds.j, s.bonds.adj_start, s.bonds.adj, cursor);
  build_adjacency(n, s.joints.i, s.joints.j, s.joints.adj_start, s.joints.adj, cursor);
  build_adjacency(n, s.flat_joints.i, s.flat_joints.j, s.flat_joints.adj_start, s.flat_joints.adj,
                  cursor);
}

}  // namespace

void save_state(const Model& model, const State& state, FileContents& out,
                const std::string& prefix) {
  Writer w(out, prefix);
  w.ints("format_version", &kCheckpointFormat, 1);
  save_particles(w, state.particles, state.pos_at_build);
  put_rows(w, "model/", std::vector<Model>{model});
  put_rows(w, "walls/", state.walls);
  save_tables(w, state);
  put_rows(w, "cracks/", state.cracks);
  put_rows(w, "energy/", std::vector<Energy>{state.energy});
  put_rows(w, "clock/", std::vector<Clock>{state.clock});
}

void load_state(const FileContents& in, const std::string& prefix, Model& model, State& state) {
  // Read and check everything into fresh objects first; only then replace (a damaged file
  // changes nothing).
  const bool current = in.datasets.count(prefix + "format_version") > 0;
  const FileContents translated = current ? FileContents{} : translate_format_1(in, prefix);
  const Reader r(current ? in : translated, prefix);
  const std::int64_t version = r.ints<std::int64_t>("format_version", 1)[0];
  if (version != kCheckpointFormat)
    fail_input("checkpoint format ", version, " is not known: this gbmpp reads formats 1 and ",
               kCheckpointFormat);
  State s;
  read_particles(r, s.particles, s.pos_at_build);
  const long n = s.particles.size();
  const Model m = read_model(r);
  s.walls = get_rows<Wall>(r, "walls/", -1);
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (!(s.walls[w].n_active >= 0 && s.walls[w].n_active <= n))
      fail_input("checkpoint wall ", w, " has ", s.walls[w].n_active, " active contacts for ", n,
                 " particles: the file is damaged");
  s.clock = get_rows<Clock>(r, "clock/", 1)[0];
  if (s.clock.lists_valid && s.pos_at_build.rows() != n)
    fail_input("checkpoint: ", s.pos_at_build.rows(), " build positions for ", n,
               " particles with valid lists: the file is damaged");
  read_tables(r, s, n, s.clock.lists_valid);
  s.cracks = get_rows<CrackEvent>(r, "cracks/", -1);
  s.energy = get_rows<Energy>(r, "energy/", 1)[0];
  s.clock.forces_valid = s.clock.lists_valid && s.clock.forces_valid;
  if (s.clock.lists_valid) rebuild_adjacency(s);

  // ---- everything read and checked: replace the state (particle buffers stay put, or are
  // retired if numpy views of them exist)
  ParticleState& p = state.particles;
  p.set_size(s.particles.size());
  visit_fields([](const FieldInfo&, auto& dst, const auto& src) { dst = src; }, p, s.particles);
  p.rtag = std::move(s.particles.rtag);
  p.next_tag = s.particles.next_tag;
  state.pos_at_build = std::move(s.pos_at_build);
  state.walls = std::move(s.walls);
  state.contacts = std::move(s.contacts);
  state.wall_contacts = std::move(s.wall_contacts);
  state.bonds = std::move(s.bonds);
  state.joints = std::move(s.joints);
  state.flat_joints = std::move(s.flat_joints);
  state.cracks = std::move(s.cracks);
  state.energy = s.energy;
  state.clock = s.clock;
  model = m;
}

}  // namespace gbm::io
