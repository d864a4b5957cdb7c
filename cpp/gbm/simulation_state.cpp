// Checkpoint of the whole engine state as named datasets (gbm::io::FileContents). Everything the
// next step reads is saved, so a restored Simulation continues bit for bit; scratch buffers
// (cell grid, history buffer, partial sums, stiffness bound) are rebuilt as they are used. The
// CSR adjacencies are a function of the pair tables and are rebuilt on load.
#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "gbm/core/errors.hpp"
#include "gbm/io/hdf5_file.hpp"
#include "gbm/simulation.hpp"
#include "gbm/simulation_detail.hpp"

namespace gbm {

namespace {

using io::Dataset;
using io::FileContents;

// uint64 keys travel as int64 with the same bits
inline std::int64_t to_i64(std::uint64_t v) {
  std::int64_t r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
inline std::uint64_t to_u64(std::int64_t v) {
  std::uint64_t r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}

class Writer {
 public:
  Writer(FileContents& f, std::string prefix) : f_(f), prefix_(std::move(prefix)) {}

  void reals(const std::string& name, const Real* p, std::size_t rows, std::size_t cols = 1) {
    Dataset& d = slot(name, rows, cols);
    d.f64.assign(p, p + rows * cols);
  }
  void reals(const std::string& name, const std::vector<Real>& v) {
    reals(name, v.data(), v.size());
  }
  template <class I>
  void ints(const std::string& name, const I* p, std::size_t rows, std::size_t cols = 1) {
    Dataset& d = slot(name, rows, cols);
    d.is_int = true;
    d.i64.resize(rows * cols);
    for (std::size_t k = 0; k < rows * cols; ++k) {
      if constexpr (std::is_same_v<I, std::uint64_t>)
        d.i64[k] = to_i64(p[k]);
      else
        d.i64[k] = static_cast<std::int64_t>(p[k]);
    }
  }
  template <class I>
  void ints(const std::string& name, const std::vector<I>& v) {
    ints(name, v.data(), v.size());
  }

 private:
  Dataset& slot(const std::string& name, std::size_t rows, std::size_t cols) {
    Dataset& d = f_.datasets[prefix_ + name];
    d = Dataset{};
    d.shape = cols == 1 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, cols};
    return d;
  }
  FileContents& f_;
  std::string prefix_;
};

class Reader {
 public:
  Reader(const FileContents& f, std::string prefix) : f_(f), prefix_(std::move(prefix)) {}

  /// rows < 0: any number of rows; the row count is returned through `rows_out`.
  std::vector<Real> reals(const std::string& name, long rows, std::size_t cols = 1) {
    return find(name, false, rows, cols).f64;
  }
  template <class I>
  std::vector<I> ints(const std::string& name, long rows, std::size_t cols = 1) {
    const Dataset& d = find(name, true, rows, cols);
    std::vector<I> out(d.i64.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      if constexpr (std::is_same_v<I, std::uint64_t>)
        out[k] = to_u64(d.i64[k]);
      else
        out[k] = static_cast<I>(d.i64[k]);
    }
    return out;
  }
  std::size_t rows(const std::string& name) {
    const auto it = f_.datasets.find(prefix_ + name);
    if (it == f_.datasets.end()) missing(name);
    return it->second.shape.empty() ? 0 : it->second.shape[0];
  }
  /// Every value of an index dataset lies in [lo, hi).
  template <class I>
  void require_range(const std::string& name, const std::vector<I>& v, long lo, long hi) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (static_cast<long>(v[k]) < lo || static_cast<long>(v[k]) >= hi)
        fail_input("checkpoint dataset ", prefix_, name, "[", k, "] = ", v[k], " is out of range [",
                   lo, ", ", hi, "): the file is damaged");
  }

 private:
  [[noreturn]] void missing(const std::string& name) {
    fail_input("checkpoint dataset ", prefix_, name,
               " is missing: the file is not a gbmpp checkpoint or is damaged");
  }
  const Dataset& find(const std::string& name, bool is_int, long rows, std::size_t cols) {
    const auto it = f_.datasets.find(prefix_ + name);
    if (it == f_.datasets.end()) missing(name);
    const Dataset& d = it->second;
    const std::size_t r = d.shape.empty() ? 0 : d.shape[0];
    const std::size_t c = d.shape.size() > 1 ? d.shape[1] : 1;
    if (d.is_int != is_int || c != cols || (rows >= 0 && r != static_cast<std::size_t>(rows)))
      fail_input("checkpoint dataset ", prefix_, name, " has the wrong type or shape (", r, " x ",
                 c, is_int ? "" : ", expected real", "; expected ",
                 rows >= 0 ? std::to_string(rows) : std::string("any"), " x ", cols,
                 "): the file is damaged");
    return d;
  }
  const FileContents& f_;
  std::string prefix_;
};

// The real columns of each table as (dataset name, column) pairs, one list for both the save
// (T const) and the load loop.
template <class T>
auto contact_columns(T& C) {
  return std::array{std::pair{"kn", &C.kn}, std::pair{"ks", &C.ks}, std::pair{"mu", &C.mu},
                    std::pair{"fn", &C.fn}, std::pair{"fs", &C.fs}, std::pair{"fx", &C.fx},
                    std::pair{"fy", &C.fy}, std::pair{"mi", &C.mi}, std::pair{"mj", &C.mj}};
}
template <class T>
auto wall_contact_columns(T& W) {
  return std::array{std::pair{"kn", &W.kn}, std::pair{"ks", &W.ks}, std::pair{"mu", &W.mu},
                    std::pair{"fn", &W.fn}, std::pair{"fs", &W.fs}, std::pair{"fx", &W.fx},
                    std::pair{"fy", &W.fy}, std::pair{"m", &W.m}};
}
template <class T>
auto bond_columns(T& B) {
  return std::array{std::pair{"fn", &B.fn}, std::pair{"fs", &B.fs},
                    std::pair{"m", &B.m},   std::pair{"released", &B.released},
                    std::pair{"fx", &B.fx}, std::pair{"fy", &B.fy},
                    std::pair{"mi", &B.mi}, std::pair{"mj", &B.mj}};
}
template <class T>
auto joint_columns(T& J) {
  return std::array{std::pair{"area", &J.area}, std::pair{"nx", &J.nx},
                    std::pair{"ny", &J.ny},     std::pair{"released", &J.released},
                    std::pair{"fx", &J.fx},     std::pair{"fy", &J.fy},
                    std::pair{"mi", &J.mi},     std::pair{"mj", &J.mj}};
}

constexpr std::size_t kWallCols = 17;
constexpr std::size_t kCrackRealCols = 5;
constexpr std::size_t kCrackIntCols = 9;

}  // namespace

void Simulation::save_state(io::FileContents& out, const std::string& prefix) const {
  Writer w(out, prefix);
  const ParticleState& P = particles;
  const std::size_t n = static_cast<std::size_t>(P.size());
  w.reals("particles/pos", P.pos.data(), n, 2);
  w.reals("particles/vel", P.vel.data(), n, 2);
  w.reals("particles/force", P.force.data(), n, 2);
  w.reals("particles/rot", P.rot.data(), n);
  w.reals("particles/spin", P.spin.data(), n);
  w.reals("particles/moment", P.moment.data(), n);
  w.reals("particles/radius", P.radius.data(), n);
  w.reals("particles/density", P.density.data(), n);
  w.reals("particles/mass", P.mass.data(), n);
  w.reals("particles/inertia", P.inertia.data(), n);
  w.ints("particles/tag", P.tag.data(), n);
  w.ints("particles/grain", P.grain.data(), n);
  w.ints("particles/mineral", P.mineral.data(), n);
  w.ints("particles/fixity", P.fixity.data(), n);
  w.ints("particles/rtag", P.rtag);
  w.reals("particles/pos_at_build", pos_at_build_.data(),
          static_cast<std::size_t>(pos_at_build_.rows()), 2);

  const Model& m = model;
  const LinearParams& l = m.linear;
  w.reals("model/real",
          std::vector<Real>{m.thickness, m.gravity.x(), m.gravity.y(), m.damping, m.safety,
                            m.timestep, m.skin, l.kn, l.ks, l.emod, l.kratio, l.fric});
  w.ints("model/int", std::vector<std::int64_t>{m.track_energy, l.deformability});

  std::vector<Real> wall_rows;
  for (const Wall& wl : walls)
    wall_rows.insert(wall_rows.end(),
                     {wl.point.x(), wl.point.y(), wl.normal.x(), wl.normal.y(), wl.velocity.x(),
                      wl.velocity.y(), wl.fric, wl.force.x(), wl.force.y(), wl.contact_stiffness,
                      static_cast<Real>(wl.n_active), wl.moved.x(), wl.moved.y(),
                      static_cast<Real>(wl.servo), wl.servo_force, wl.servo_gain, wl.servo_vmax});
  w.reals("walls", wall_rows.data(), walls.size(), kWallCols);

  const ContactTable& C = contacts_;
  w.ints("contacts/i", C.i);
  w.ints("contacts/j", C.j);
  w.ints("contacts/key", C.key);
  for (const auto& [name, v] : contact_columns(C)) w.reals(std::string("contacts/") + name, *v);

  const WallContactTable& W = wall_contacts_;
  w.ints("wall_contacts/p", W.p);
  w.ints("wall_contacts/w", W.w);
  w.ints("wall_contacts/key", W.key);
  for (const auto& [name, v] : wall_contact_columns(W))
    w.reals(std::string("wall_contacts/") + name, *v);

  const BondTable& B = bonds_;
  const std::size_t nb = static_cast<std::size_t>(B.size());
  w.ints("bonds/ta", B.ta);
  w.ints("bonds/tb", B.tb);
  w.ints("bonds/i", B.i);
  w.ints("bonds/j", B.j);
  std::vector<Real> bp, bs;
  for (std::size_t b = 0; b < nb; ++b) {
    const BondParams& p = B.params[b];
    bp.insert(bp.end(), {p.kn, p.ks, p.ten, p.coh, p.tan_fa, p.mcf});
    bs.insert(bs.end(), {B.section[b].radius, B.section[b].area, B.section[b].inertia});
  }
  w.reals("bonds/params", bp.data(), nb, 6);
  w.reals("bonds/section", bs.data(), nb, 3);
  w.ints("bonds/state", B.state);
  w.ints("bonds/fresh", B.fresh);
  for (const auto& [name, v] : bond_columns(B)) w.reals(std::string("bonds/") + name, *v);

  const JointTable& J = joints_;
  const std::size_t nj = static_cast<std::size_t>(J.size());
  w.ints("joints/ta", J.ta);
  w.ints("joints/tb", J.tb);
  w.ints("joints/i", J.i);
  w.ints("joints/j", J.j);
  w.ints("joints/key", J.key);
  std::vector<Real> jp, jv;
  std::vector<std::int64_t> jstate;
  for (std::size_t q = 0; q < nj; ++q) {
    const JointParams& p = J.params[q];
    jp.insert(jp.end(), {p.kn, p.ks, p.fric, p.tan_da, p.ten, p.coh, p.tan_fa});
    jv.insert(jv.end(), {J.vars[q].un, J.vars[q].dil, J.vars[q].fn, J.vars[q].fs});
    jstate.push_back(J.vars[q].state);
  }
  w.reals("joints/params", jp.data(), nj, 7);
  w.reals("joints/vars", jv.data(), nj, 4);
  w.ints("joints/state", jstate);
  w.ints("joints/slip", J.slip);
  w.ints("joints/fresh", J.fresh);
  for (const auto& [name, v] : joint_columns(J)) w.reals(std::string("joints/") + name, *v);

  std::vector<Real> cr;
  std::vector<std::int64_t> ci;
  for (const CrackEvent& e : cracks_) {
    cr.insert(cr.end(), {e.time, e.x, e.y, e.angle, e.energy});
    ci.insert(ci.end(), {e.step, e.tag_a, e.tag_b, e.family, e.mode, e.grain_a, e.grain_b,
                         e.mineral_a, e.mineral_b});
  }
  w.reals("cracks/real", cr.data(), cracks_.size(), kCrackRealCols);
  w.ints("cracks/int", ci.data(), cracks_.size(), kCrackIntCols);

  const Energy& e = energy_;
  w.reals("energy", std::vector<Real>{e.kinetic, e.strain, e.strain_bond, e.strain_joint,
                                      e.work_boundary, e.work_body, e.dissipated_damping,
                                      e.dissipated_friction, e.dissipated_bond});
  w.reals("scalars/real",
          std::vector<Real>{strain_pending_, strain_bond_pending_, strain_joint_pending_, dt_,
                            dt_prev_, dt_limit_, max_disp_, time_, max_timestep_ratio_});
  w.ints("scalars/int", std::vector<std::int64_t>{step_, n_rebuilds_, timestep_exceedances_,
                                                  lists_valid_, forces_valid_, P.next_tag});
}

void Simulation::load_state(const io::FileContents& in, const std::string& prefix) {
  // Read and check everything first; only then replace the state (a damaged file changes
  // nothing).
  Reader r(in, prefix);
  const long n = static_cast<long>(r.rows("particles/radius"));
  const auto pos = r.reals("particles/pos", n, 2);
  const auto vel = r.reals("particles/vel", n, 2);
  const auto force = r.reals("particles/force", n, 2);
  const auto rot = r.reals("particles/rot", n);
  const auto spin = r.reals("particles/spin", n);
  const auto moment = r.reals("particles/moment", n);
  const auto radius = r.reals("particles/radius", n);
  const auto density = r.reals("particles/density", n);
  const auto mass = r.reals("particles/mass", n);
  const auto inertia = r.reals("particles/inertia", n);
  const auto tag = r.ints<Tag>("particles/tag", n);
  const auto grain = r.ints<std::int32_t>("particles/grain", n);
  const auto mineral = r.ints<std::int32_t>("particles/mineral", n);
  const auto fixity = r.ints<std::uint8_t>("particles/fixity", n);
  const auto rtag = r.ints<Index>("particles/rtag", -1);
  const auto pos_build = r.reals("particles/pos_at_build", -1, 2);
  r.require_range("particles/rtag", rtag, -1, n);
  r.require_range("particles/tag", tag, 0, static_cast<long>(rtag.size()));
  for (long k = 0; k < n; ++k)
    if (rtag[static_cast<std::size_t>(tag[k])] != k)
      fail_input("checkpoint dataset ", prefix, "particles/rtag does not map tag ", tag[k],
                 " back to row ", k, ": the file is damaged");

  const auto model_real = r.reals("model/real", 12);
  const auto model_int = r.ints<std::int64_t>("model/int", 2);
  const long n_walls = static_cast<long>(r.rows("walls"));
  const auto wall_rows = r.reals("walls", n_walls, kWallCols);

  const auto scalars_int = r.ints<std::int64_t>("scalars/int", 6);
  const bool lists_valid = scalars_int[3] != 0;
  // every tag ever issued has an rtag slot: add_discs appends at next_tag
  if (scalars_int[5] != static_cast<std::int64_t>(rtag.size()))
    fail_input("checkpoint: next tag ", scalars_int[5], " does not follow the ", rtag.size(),
               " tags issued: the file is damaged");
  if (lists_valid && static_cast<long>(pos_build.size() / 2) != n)
    fail_input("checkpoint: ", pos_build.size() / 2, " build positions for ", n,
               " particles with valid lists: the file is damaged");
  // the model must pass the checks its setters apply
  require_positive("checkpoint thickness", model_real[0]);
  require_finite("checkpoint gravity x", model_real[1]);
  require_finite("checkpoint gravity y", model_real[2]);
  if (!(model_real[3] >= 0.0 && model_real[3] < 1.0))
    fail_input("checkpoint damping = ", model_real[3], " is not allowed: it lies in [0, 1)");
  if (!(model_real[4] > 0.0 && model_real[4] <= 1.0))
    fail_input("checkpoint safety = ", model_real[4], " is not allowed: it lies in (0, 1]");
  for (int k : {5, 6, 7, 8, 9, 10, 11})
    require_non_negative("checkpoint model value", model_real[k]);
  for (long w = 0; w < n_walls; ++w) {
    const Real active = wall_rows[kWallCols * w + 10];
    if (!(active >= 0.0 && active <= static_cast<Real>(n)))
      fail_input("checkpoint wall ", w, " has ", active, " active contacts for ", n,
                 " particles: the file is damaged");
  }
  // tables of a valid list are used as they are by the next step: their rows must exist
  const long row_hi = lists_valid ? n : std::numeric_limits<long>::max();

  ContactTable C;
  const long nc = static_cast<long>(r.rows("contacts/i"));
  C.i = r.ints<Index>("contacts/i", nc);
  C.j = r.ints<Index>("contacts/j", nc);
  r.require_range("contacts/i", C.i, 0, row_hi);
  r.require_range("contacts/j", C.j, 0, row_hi);
  C.key = r.ints<std::uint64_t>("contacts/key", nc);
  for (const auto& [name, v] : contact_columns(C))
    *v = r.reals(std::string("contacts/") + name, nc);

  WallContactTable W;
  const long nw = static_cast<long>(r.rows("wall_contacts/p"));
  W.p = r.ints<Index>("wall_contacts/p", nw);
  W.w = r.ints<int>("wall_contacts/w", nw);
  r.require_range("wall_contacts/p", W.p, 0, row_hi);
  r.require_range("wall_contacts/w", W.w, 0, lists_valid ? n_walls : row_hi);
  W.key = r.ints<std::uint64_t>("wall_contacts/key", nw);
  for (const auto& [name, v] : wall_contact_columns(W))
    *v = r.reals(std::string("wall_contacts/") + name, nw);

  BondTable B;
  const long nb = static_cast<long>(r.rows("bonds/ta"));
  B.ta = r.ints<Tag>("bonds/ta", nb);
  B.tb = r.ints<Tag>("bonds/tb", nb);
  B.i = r.ints<Index>("bonds/i", nb);
  B.j = r.ints<Index>("bonds/j", nb);
  r.require_range("bonds/i", B.i, 0, row_hi);
  r.require_range("bonds/j", B.j, 0, row_hi);
  const auto bp = r.reals("bonds/params", nb, 6);
  const auto bs = r.reals("bonds/section", nb, 3);
  for (long b = 0; b < nb; ++b) {
    const Real* p = &bp[6 * b];
    B.params.push_back(BondParams{p[0], p[1], p[2], p[3], p[4], p[5]});
    BondSection s;
    s.radius = bs[3 * b];
    s.area = bs[3 * b + 1];
    s.inertia = bs[3 * b + 2];
    B.section.push_back(s);
  }
  B.state = r.ints<std::uint8_t>("bonds/state", nb);
  B.fresh = r.ints<std::uint8_t>("bonds/fresh", nb);
  for (const auto& [name, v] : bond_columns(B)) *v = r.reals(std::string("bonds/") + name, nb);

  JointTable J;
  const long nj = static_cast<long>(r.rows("joints/ta"));
  J.ta = r.ints<Tag>("joints/ta", nj);
  J.tb = r.ints<Tag>("joints/tb", nj);
  J.i = r.ints<Index>("joints/i", nj);
  J.j = r.ints<Index>("joints/j", nj);
  r.require_range("joints/i", J.i, 0, row_hi);
  r.require_range("joints/j", J.j, 0, row_hi);
  J.key = r.ints<std::uint64_t>("joints/key", nj);
  const auto jp = r.reals("joints/params", nj, 7);
  const auto jv = r.reals("joints/vars", nj, 4);
  const auto jstate = r.ints<std::uint8_t>("joints/state", nj);
  for (long q = 0; q < nj; ++q) {
    const Real* p = &jp[7 * q];
    J.params.push_back(JointParams{p[0], p[1], p[2], p[3], p[4], p[5], p[6]});
    JointVars v;
    v.un = jv[4 * q];
    v.dil = jv[4 * q + 1];
    v.fn = jv[4 * q + 2];
    v.fs = jv[4 * q + 3];
    v.state = jstate[q];
    J.vars.push_back(v);
  }
  J.slip = r.ints<std::uint8_t>("joints/slip", nj);
  J.fresh = r.ints<std::uint8_t>("joints/fresh", nj);
  for (const auto& [name, v] : joint_columns(J)) *v = r.reals(std::string("joints/") + name, nj);
  J.sorted_keys = J.key;
  std::sort(J.sorted_keys.begin(), J.sorted_keys.end());

  const long ncr = static_cast<long>(r.rows("cracks/real"));
  const auto cr = r.reals("cracks/real", ncr, kCrackRealCols);
  const auto ci = r.ints<std::int64_t>("cracks/int", ncr, kCrackIntCols);
  std::vector<CrackEvent> cracks(static_cast<std::size_t>(ncr));
  for (long k = 0; k < ncr; ++k) {
    CrackEvent& e = cracks[k];
    const Real* a = &cr[kCrackRealCols * k];
    const std::int64_t* b = &ci[kCrackIntCols * k];
    e.time = a[0];
    e.x = a[1];
    e.y = a[2];
    e.angle = a[3];
    e.energy = a[4];
    e.step = b[0];
    e.tag_a = b[1];
    e.tag_b = b[2];
    e.family = static_cast<std::uint8_t>(b[3]);
    e.mode = static_cast<std::uint8_t>(b[4]);
    e.grain_a = static_cast<std::int32_t>(b[5]);
    e.grain_b = static_cast<std::int32_t>(b[6]);
    e.mineral_a = static_cast<std::int32_t>(b[7]);
    e.mineral_b = static_cast<std::int32_t>(b[8]);
  }
  const auto energy = r.reals("energy", 9);
  const auto scalars_real = r.reals("scalars/real", 9);

  // ---- everything read and checked: replace the state
  ParticleState& P = particles;
  P.set_size(static_cast<Index>(n));
  std::copy(pos.begin(), pos.end(), P.pos.data());
  std::copy(vel.begin(), vel.end(), P.vel.data());
  std::copy(force.begin(), force.end(), P.force.data());
  std::copy(rot.begin(), rot.end(), P.rot.data());
  std::copy(spin.begin(), spin.end(), P.spin.data());
  std::copy(moment.begin(), moment.end(), P.moment.data());
  std::copy(radius.begin(), radius.end(), P.radius.data());
  std::copy(density.begin(), density.end(), P.density.data());
  std::copy(mass.begin(), mass.end(), P.mass.data());
  std::copy(inertia.begin(), inertia.end(), P.inertia.data());
  std::copy(tag.begin(), tag.end(), P.tag.data());
  std::copy(grain.begin(), grain.end(), P.grain.data());
  std::copy(mineral.begin(), mineral.end(), P.mineral.data());
  std::copy(fixity.begin(), fixity.end(), P.fixity.data());
  P.rtag = rtag;
  P.next_tag = scalars_int[5];
  pos_at_build_.resize(static_cast<Index>(pos_build.size() / 2), 2);
  std::copy(pos_build.begin(), pos_build.end(), pos_at_build_.data());

  model.thickness = model_real[0];
  model.gravity = Vec2(model_real[1], model_real[2]);
  model.damping = model_real[3];
  model.safety = model_real[4];
  model.timestep = model_real[5];
  model.skin = model_real[6];
  model.linear.kn = model_real[7];
  model.linear.ks = model_real[8];
  model.linear.emod = model_real[9];
  model.linear.kratio = model_real[10];
  model.linear.fric = model_real[11];
  model.track_energy = model_int[0] != 0;
  model.linear.deformability = model_int[1] != 0;

  walls.assign(static_cast<std::size_t>(n_walls), Wall{});
  for (long k = 0; k < n_walls; ++k) {
    const Real* a = &wall_rows[kWallCols * k];
    Wall& wl = walls[k];
    wl.point = Vec2(a[0], a[1]);
    wl.normal = Vec2(a[2], a[3]);
    wl.velocity = Vec2(a[4], a[5]);
    wl.fric = a[6];
    wl.force = Vec2(a[7], a[8]);
    wl.contact_stiffness = a[9];
    wl.n_active = static_cast<int>(a[10]);
    wl.moved = Vec2(a[11], a[12]);
    wl.servo = a[13] != 0.0;
    wl.servo_force = a[14];
    wl.servo_gain = a[15];
    wl.servo_vmax = a[16];
  }

  contacts_ = std::move(C);
  wall_contacts_ = std::move(W);
  bonds_ = std::move(B);
  joints_ = std::move(J);
  cracks_ = std::move(cracks);
  const Index ni = static_cast<Index>(n);
  if (lists_valid) {
    detail::build_adjacency(ni, contacts_.i, contacts_.j, contacts_.adj_start, contacts_.adj,
                            grid_.cursor);
    detail::build_adjacency(ni, bonds_.i, bonds_.j, bonds_.adj_start, bonds_.adj, grid_.cursor);
    detail::build_adjacency(ni, joints_.i, joints_.j, joints_.adj_start, joints_.adj, grid_.cursor);
  }

  energy_ = Energy{energy[0], energy[1], energy[2], energy[3], energy[4],
                   energy[5], energy[6], energy[7], energy[8]};
  strain_pending_ = scalars_real[0];
  strain_bond_pending_ = scalars_real[1];
  strain_joint_pending_ = scalars_real[2];
  dt_ = scalars_real[3];
  dt_prev_ = scalars_real[4];
  dt_limit_ = scalars_real[5];
  max_disp_ = scalars_real[6];
  time_ = scalars_real[7];
  max_timestep_ratio_ = scalars_real[8];
  step_ = scalars_int[0];
  n_rebuilds_ = scalars_int[1];
  timestep_exceedances_ = scalars_int[2];
  lists_valid_ = lists_valid;
  forces_valid_ = lists_valid && scalars_int[4] != 0;
}

}  // namespace gbm
