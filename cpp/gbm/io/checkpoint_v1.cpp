// Checkpoints of gbmpp 0.1.0 (format 1) held their scalars in positional records (model/real
// [0..11], walls with 17 columns, bonds/params with 6, ...) and named the particle arrays by
// their C++ members (particles/pos). This file maps each of them to the format-2 name, so that
// one reader (io/checkpoint.cpp) checks and loads both.
#include <map>
#include <utility>

#include "gbm/io/checkpoint.hpp"
#include "gbm/io/checkpoint_columns.hpp"

namespace gbm::io {

namespace {

// format-1 particle datasets and their format-2 names (gbm::visit_fields)
const std::pair<const char*, const char*> kParticleNames[] = {
    {"pos", "positions"},    {"vel", "velocities"},   {"force", "forces"}, {"rot", "rotations"},
    {"spin", "spins"},       {"moment", "moments"},   {"radius", "radii"}, {"density", "densities"},
    {"mass", "masses"},      {"inertia", "inertias"}, {"tag", "tags"},     {"grain", "grains"},
    {"mineral", "minerals"}, {"fixity", "fixity"},    {"rtag", "rtag"}};

// format-1 table columns renamed in format 2 (one name from the C++ column to the Python key)
const std::pair<const char*, const char*> kColumnNames[] = {
    {"bonds/ta", "bonds/tag_a"},
    {"bonds/tb", "bonds/tag_b"},
    {"bonds/m", "bonds/moment"},
    {"joints/ta", "joints/tag_a"},
    {"joints/tb", "joints/tag_b"},
    {"wall_contacts/p", "wall_contacts/particle"},
    {"wall_contacts/w", "wall_contacts/wall"},
    {"wall_contacts/m", "wall_contacts/moment"}};

/// Splits the columns of one positional record into named datasets.
class Split {
 public:
  Split(const FileContents& in, FileContents& out, const std::string& prefix)
      : in_(in), out_(out), prefix_(prefix) {}

  /// The record's rows × cols values, after its shape is checked (cols: the format-1 width).
  const Dataset& record(const std::string& name, std::size_t cols, bool is_int) {
    const auto it = in_.datasets.find(prefix_ + name);
    if (it == in_.datasets.end())
      fail_input("checkpoint dataset ", prefix_, name,
                 " is missing: the file is not a gbmpp checkpoint or is damaged");
    const Dataset& d = it->second;
    const std::size_t c = d.shape.size() > 1 ? d.shape[1] : (d.shape.empty() ? 0 : 1);
    const bool flat = d.shape.size() == 1;  // a one-row record was stored flat
    if (d.is_int != is_int || (!flat && c != cols) || (flat && d.shape[0] != cols && cols != 1))
      fail_input("checkpoint dataset ", prefix_, name, " has the wrong type or shape for a ",
                 "format-1 record of ", cols, " columns: the file is damaged");
    return d;
  }

  /// Column `col` (of `width` consecutive columns) of `rec` as dataset `name` (width 2: N × 2).
  void column(const Dataset& rec, std::size_t cols, std::size_t col, const std::string& name,
              std::size_t width = 1, bool as_int = false) {
    const std::size_t rows = rec.shape.size() > 1 ? rec.shape[0] : 1;
    Dataset d;
    d.shape = width == 1 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, width};
    d.is_int = as_int || rec.is_int;
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t k = 0; k < width; ++k) {
        const std::size_t at = r * cols + col + k;
        if (d.is_int)
          d.i64.push_back(rec.is_int ? rec.i64[at] : static_cast<std::int64_t>(rec.f64[at]));
        else
          d.f64.push_back(rec.f64[at]);
      }
    out_.datasets[prefix_ + name] = std::move(d);
  }

  /// Dataset `from` under a new name (unchanged contents).
  void rename(const std::string& from, const std::string& to) {
    const auto it = out_.datasets.find(prefix_ + from);
    if (it == out_.datasets.end()) return;  // the reader names what is missing
    Dataset d = std::move(it->second);
    out_.datasets.erase(it);
    out_.datasets[prefix_ + to] = std::move(d);
  }

  void drop(const std::string& name) { out_.datasets.erase(prefix_ + name); }

 private:
  const FileContents& in_;
  FileContents& out_;
  std::string prefix_;
};

void translate_model(Split& s) {
  const Dataset& real = s.record("model/real", 12, false);
  const char* names[] = {"thickness",     "gravity",    "",          "damping",   "safety",
                         "timestep",      "skin",       "linear/kn", "linear/ks", "linear/emod",
                         "linear/kratio", "linear/fric"};
  for (std::size_t k = 0; k < 12; ++k)
    if (k == 1)
      s.column(real, 12, 1, "model/gravity", 2);
    else if (k != 2)
      s.column(real, 12, k, std::string("model/") + names[k]);
  const Dataset& flags = s.record("model/int", 2, true);
  s.column(flags, 2, 0, "model/track_energy");
  s.column(flags, 2, 1, "model/linear/deformability");
  s.drop("model/real");
  s.drop("model/int");
}

void translate_walls(Split& s) {
  const Dataset& w = s.record("walls", 17, false);
  const std::pair<const char*, std::size_t> vec2[] = {
      {"point", 0}, {"normal", 2}, {"velocity", 4}, {"force", 7}, {"moved", 11}};
  for (const auto& [name, col] : vec2) s.column(w, 17, col, std::string("walls/") + name, 2);
  const std::pair<const char*, std::size_t> one[] = {{"fric", 6},
                                                     {"contact_stiffness", 9},
                                                     {"servo_force", 14},
                                                     {"servo_gain", 15},
                                                     {"servo_vmax", 16}};
  for (const auto& [name, col] : one) s.column(w, 17, col, std::string("walls/") + name);
  s.column(w, 17, 10, "walls/n_active", 1, true);
  s.column(w, 17, 13, "walls/servo", 1, true);
  s.drop("walls");
}

void translate_links(Split& s) {
  const Dataset& bp = s.record("bonds/params", 6, false);
  const char* pb[] = {"pb_kn", "pb_ks", "pb_ten", "pb_coh", "tan_pb_fa", "pb_mcf"};
  for (std::size_t k = 0; k < 6; ++k) s.column(bp, 6, k, std::string("bonds/params/") + pb[k]);
  const Dataset& bs = s.record("bonds/section", 3, false);
  const char* sec[] = {"radius", "area", "inertia"};
  for (std::size_t k = 0; k < 3; ++k) s.column(bs, 3, k, std::string("bonds/section/") + sec[k]);
  const Dataset& jp = s.record("joints/params", 7, false);
  const char* sj[] = {"sj_kn", "sj_ks", "sj_fric", "tan_sj_da", "sj_ten", "sj_coh", "tan_sj_fa"};
  for (std::size_t k = 0; k < 7; ++k) s.column(jp, 7, k, std::string("joints/params/") + sj[k]);
  const Dataset& jv = s.record("joints/vars", 4, false);
  const char* vars[] = {"un", "dilation", "fn", "fs"};
  for (std::size_t k = 0; k < 4; ++k) s.column(jv, 4, k, std::string("joints/vars/") + vars[k]);
  s.rename("joints/state", "joints/vars/state");
  for (const char* name : {"bonds/params", "bonds/section", "joints/params", "joints/vars"})
    s.drop(name);
}

void translate_cracks_and_clock(Split& s) {
  const Dataset& cr = s.record("cracks/real", 5, false);
  const char* real[] = {"time", "x", "y", "angle", "energy"};
  for (std::size_t k = 0; k < 5; ++k) s.column(cr, 5, k, std::string("cracks/") + real[k]);
  const Dataset& ci = s.record("cracks/int", 9, true);
  const char* ints[] = {"step",    "tag_a",   "tag_b",     "family",   "mode",
                        "grain_a", "grain_b", "mineral_a", "mineral_b"};
  for (std::size_t k = 0; k < 9; ++k) s.column(ci, 9, k, std::string("cracks/") + ints[k]);
  const Dataset& e = s.record("energy", 9, false);
  const char* energy[] = {
      "kinetic",        "strain",    "strain_bond",        "strain_joint",
      "work_boundary",  "work_body", "dissipated_damping", "dissipated_friction",
      "dissipated_bond"};
  for (std::size_t k = 0; k < 9; ++k) s.column(e, 9, k, std::string("energy/") + energy[k]);
  const Dataset& sr = s.record("scalars/real", 9, false);
  const char* clock_real[] = {"strain_pending",
                              "strain_bond_pending",
                              "strain_joint_pending",
                              "dt",
                              "dt_prev",
                              "dt_limit",
                              "max_disp",
                              "time",
                              "max_timestep_ratio"};
  for (std::size_t c = 0; c < 9; ++c) s.column(sr, 9, c, std::string("clock/") + clock_real[c]);
  const Dataset& si = s.record("scalars/int", 6, true);
  const char* clock_int[] = {"step", "n_rebuilds", "timestep_exceedances", "lists_valid",
                             "forces_valid"};
  for (std::size_t c = 0; c < 5; ++c) s.column(si, 6, c, std::string("clock/") + clock_int[c]);
  s.column(si, 6, 5, "particles/next_tag");
  for (const char* name : {"cracks/real", "cracks/int", "energy", "scalars/real", "scalars/int"})
    s.drop(name);
}

}  // namespace

FileContents translate_format_1(const FileContents& in, const std::string& prefix) {
  FileContents out = in;
  Split s(in, out, prefix);
  for (const auto& [from, to] : kParticleNames)
    s.rename(std::string("particles/") + from, std::string("particles/") + to);
  s.rename("particles/pos_at_build", "particles/positions_at_build");
  for (const auto& [from, to] : kColumnNames) s.rename(from, to);
  translate_model(s);
  translate_walls(s);
  translate_links(s);
  translate_cracks_and_clock(s);
  const std::int64_t version = kCheckpointFormat;
  detail::Writer w(out, prefix);
  w.ints("format_version", &version, 1);
  return out;
}

}  // namespace gbm::io
