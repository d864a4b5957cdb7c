// Internal to the checkpoint: typed access to the named datasets of a FileContents, and the
// conversion of table columns and of vectors of structs (one dataset per member) both ways.
#pragma once

#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "gbm/core/errors.hpp"
#include "gbm/core/model.hpp"
#include "gbm/engine_state.hpp"
#include "gbm/io/hdf5_file.hpp"

namespace gbm::io::detail {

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
    slot(name, rows, cols).f64.assign(p, p + rows * cols);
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
  /// A column of numbers (reals or integers by its type).
  template <class T>
  void column(const std::string& name, const std::vector<T>& v) {
    if constexpr (std::is_floating_point_v<T>)
      reals(name, v.data(), v.size());
    else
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

  /// rows < 0: any number of rows.
  std::vector<Real> reals(const std::string& name, long rows, std::size_t cols = 1) const {
    return find(name, false, rows, cols).f64;
  }
  template <class I>
  std::vector<I> ints(const std::string& name, long rows, std::size_t cols = 1) const {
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
  template <class T>
  void column(const std::string& name, long rows, std::vector<T>& out) const {
    if constexpr (std::is_floating_point_v<T>)
      out = reals(name, rows);
    else
      out = ints<T>(name, rows);
  }
  bool has(const std::string& name) const { return f_.datasets.count(prefix_ + name) > 0; }
  std::size_t rows(const std::string& name) const {
    const auto it = f_.datasets.find(prefix_ + name);
    if (it == f_.datasets.end()) missing(name);
    return it->second.shape.empty() ? 0 : it->second.shape[0];
  }
  /// Every value of an index dataset lies in [lo, hi).
  template <class I>
  void require_range(const std::string& name, const std::vector<I>& v, long lo, long hi) const {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (static_cast<long>(v[k]) < lo || static_cast<long>(v[k]) >= hi)
        fail_input("checkpoint dataset ", prefix_, name, "[", k, "] = ", v[k], " is out of range [",
                   lo, ", ", hi, "): the file is damaged");
  }
  const std::string& prefix() const { return prefix_; }

 private:
  [[noreturn]] void missing(const std::string& name) const {
    fail_input("checkpoint dataset ", prefix_, name,
               " is missing: the file is not a gbmpp checkpoint or is damaged");
  }
  const Dataset& find(const std::string& name, bool is_int, long rows, std::size_t cols) const {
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

template <class T>
inline constexpr bool kAlwaysFalse = false;

/// The member list of each struct stored as rows: f(name, s.member) per member.
template <class F, class S>
void visit_members(F&& f, S& s) {
  using T = std::remove_const_t<S>;
  if constexpr (std::is_same_v<T, BondParams>)
    visit_bond_params(f, s);
  else if constexpr (std::is_same_v<T, BondSection>)
    visit_bond_section(f, s);
  else if constexpr (std::is_same_v<T, JointParams>)
    visit_joint_params(f, s);
  else if constexpr (std::is_same_v<T, JointVars>)
    visit_joint_vars(f, s);
  else if constexpr (std::is_same_v<T, FlatJointParams>)
    visit_flat_joint_params(f, s);
  else if constexpr (std::is_same_v<T, FlatJointGeometry>)
    visit_flat_joint_geometry(f, s);
  else if constexpr (std::is_same_v<T, FlatJointVars>)
    visit_flat_joint_vars(f, s);
  else if constexpr (std::is_same_v<T, Wall>)
    visit_wall_fields(f, s);
  else if constexpr (std::is_same_v<T, CrackEvent>)
    visit_crack_fields(f, s);
  else if constexpr (std::is_same_v<T, Energy>)
    visit_energy(f, s);
  else if constexpr (std::is_same_v<T, Model>)
    visit_model(f, s);
  else if constexpr (std::is_same_v<T, Clock>)
    visit_clock(f, s);
  else
    static_assert(kAlwaysFalse<T>, "no member list for this struct");
}

/// How a member is stored: a real, an integer (ints, bools, enums) or a 2-vector (two reals).
enum class Kind { kReal, kInt, kVec2 };
template <class M>
constexpr Kind kind_of() {
  if constexpr (std::is_same_v<M, Vec2>)
    return Kind::kVec2;
  else if constexpr (std::is_floating_point_v<M>)
    return Kind::kReal;
  else
    return Kind::kInt;
}

/// One member over all rows, as its dataset holds it.
struct MemberColumn {
  std::string name;
  Kind kind;
  std::vector<Real> f64;
  std::vector<std::int64_t> i64;
};

template <class S>
std::vector<MemberColumn> member_columns() {
  std::vector<MemberColumn> cols;
  const S probe{};
  visit_members(
      [&cols](const char* name, const auto& m) {
        cols.push_back({name, kind_of<std::decay_t<decltype(m)>>(), {}, {}});
      },
      probe);
  return cols;
}

/// A vector of structs as one dataset per member, `prefix` + member name.
template <class S>
void put_rows(Writer& w, const std::string& prefix, const std::vector<S>& rows) {
  std::vector<MemberColumn> cols = member_columns<S>();
  for (const S& row : rows) {
    std::size_t k = 0;
    visit_members(
        [&cols, &k](const char*, const auto& m) {
          MemberColumn& c = cols[k++];
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, Vec2>) {
            c.f64.push_back(m.x());
            c.f64.push_back(m.y());
          } else if constexpr (std::is_floating_point_v<M>) {
            c.f64.push_back(m);
          } else {
            c.i64.push_back(static_cast<std::int64_t>(m));
          }
        },
        row);
  }
  for (const MemberColumn& c : cols) {
    const std::string name = prefix + c.name;
    if (c.kind == Kind::kInt)
      w.ints(name, c.i64.data(), rows.size());
    else
      w.reals(name, c.f64.data(), rows.size(), c.kind == Kind::kVec2 ? 2 : 1);
  }
}

/// The inverse of put_rows: `n` rows (n < 0: as many as the first member's dataset holds).
template <class S>
std::vector<S> get_rows(const Reader& r, const std::string& prefix, long n) {
  std::vector<MemberColumn> cols = member_columns<S>();
  if (n < 0) n = static_cast<long>(r.rows(prefix + cols.front().name));
  for (MemberColumn& c : cols) {
    if (c.kind == Kind::kInt)
      c.i64 = r.ints<std::int64_t>(prefix + c.name, n);
    else
      c.f64 = r.reals(prefix + c.name, n, c.kind == Kind::kVec2 ? 2 : 1);
  }
  std::vector<S> rows(static_cast<std::size_t>(n));
  for (long row = 0; row < n; ++row) {
    std::size_t k = 0;
    visit_members(
        [&cols, &k, row](const char*, auto& m) {
          const MemberColumn& c = cols[k++];
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, Vec2>)
            m = Vec2(c.f64[2 * row], c.f64[2 * row + 1]);
          else if constexpr (std::is_floating_point_v<M>)
            m = c.f64[row];
          else
            m = static_cast<M>(c.i64[row]);
        },
        rows[row]);
  }
  return rows;
}

/// A table column: numbers as one dataset, structs as one group of member datasets.
template <class T>
void put_column(Writer& w, const std::string& name, const std::vector<T>& v) {
  if constexpr (std::is_arithmetic_v<T>)
    w.column(name, v);
  else
    put_rows(w, name + "/", v);
}

template <class T>
void get_column(const Reader& r, const std::string& name, long rows, std::vector<T>& v) {
  if constexpr (std::is_arithmetic_v<T>)
    r.column(name, rows, v);
  else
    v = get_rows<T>(r, name + "/", rows);
}

}  // namespace gbm::io::detail
