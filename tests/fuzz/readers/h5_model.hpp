// An HDF5 file as plain data (groups, datasets of rank 1 or 2, scalar attributes), loaded from a
// valid file that the project's own writer made, edited by a recipe of mutations that the fuzzer
// input spells, and written back with io::H5File. Loading what the writer wrote keeps the fuzzers
// in step with the file layout: a new dataset is mutated without a change here.
#pragma once
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "io/file_check.hpp"
#include "io/hdf5_file.hpp"

namespace sheardem::fuzz {

enum class Kind { f64, i64, i32, u64, str };

struct Dataset {
  std::string path;
  Kind kind = Kind::f64;
  std::vector<hsize_t> dims;  // rank 1 or 2
  // The values, in the vector of its kind (the others empty), row-major.
  std::vector<double> f;
  std::vector<std::int64_t> i;
  std::vector<std::int32_t> i32;
  std::vector<std::uint64_t> u;
  std::vector<std::string> s;
  std::size_t size() const {
    switch (kind) {
      case Kind::f64: return f.size();
      case Kind::i64: return i.size();
      case Kind::i32: return i32.size();
      case Kind::u64: return u.size();
      case Kind::str: return s.size();
    }
    return 0;
  }
};

struct Attr {
  std::string object, name;
  Kind kind = Kind::f64;  // f64, i64, u64 or str
  double f = 0;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  std::string s;
};

struct Model {
  std::vector<std::string> groups;  // parents before children
  std::vector<Dataset> datasets;
  std::vector<Attr> attrs;
};

namespace detail {

inline void load_attrs(const io::H5File& f, const std::string& object, Model& m) {
  for (const std::string& name : f.attr_names(object)) {
    Attr a;
    a.object = object;
    a.name = name;
    switch (f.attr_kind(object, name)) {
      case io::AttrKind::floating:
        a.kind = Kind::f64;
        a.f = f.read_attr<double>(object, name);
        break;
      case io::AttrKind::integer:
        try {
          a.i = f.read_attr<std::int64_t>(object, name);
          a.kind = Kind::i64;
        } catch (const io::FileError&) {
          a.u = f.read_attr<std::uint64_t>(object, name);
          a.kind = Kind::u64;
        }
        break;
      case io::AttrKind::string:
        a.kind = Kind::str;
        a.s = f.read_string_attr(object, name);
        break;
      case io::AttrKind::other:
        harness_error("attribute of an unknown kind: " + object + " " + name);
    }
    m.attrs.push_back(std::move(a));
  }
}

template <class T>
std::vector<T> read_any(const io::H5File& f, const Dataset& d) {
  return d.dims.size() == 1 ? f.read_1d<T>(d.path, std::size_t(d.dims[0]))
                            : f.read_2d<T>(d.path, std::size_t(d.dims[0]), std::size_t(d.dims[1]));
}

inline void load_group(const io::H5File& f, const std::string& group, Model& m) {
  load_attrs(f, group, m);
  for (const std::string& name : f.children(group)) {
    const std::string path = (group == "/" ? "" : group) + "/" + name;
    if (!f.is_dataset(path)) {
      m.groups.push_back(path);
      load_group(f, path, m);
      continue;
    }
    Dataset d;
    d.path = path;
    d.dims = f.shape(path);
    if (d.dims.empty() || d.dims.size() > 2) harness_error("a dataset of rank other than 1, 2: " + path);
    switch (f.dataset_kind(path)) {
      case io::AttrKind::floating:
        d.kind = Kind::f64;
        d.f = read_any<double>(f, d);
        break;
      case io::AttrKind::integer:
        if (f.element_size(path) == 4) {
          d.kind = Kind::i32;
          d.i32 = read_any<std::int32_t>(f, d);
        } else {
          try {
            d.u = read_any<std::uint64_t>(f, d);
            d.kind = Kind::u64;
          } catch (const io::FileError&) {
            d.i = read_any<std::int64_t>(f, d);
            d.kind = Kind::i64;
          }
        }
        break;
      case io::AttrKind::string:
        d.kind = Kind::str;
        d.s = f.read_strings(path);
        break;
      case io::AttrKind::other:
        harness_error("a dataset of an unknown kind: " + path);
    }
    m.datasets.push_back(std::move(d));
    load_attrs(f, path, m);
  }
}

template <class T>
void write_any(io::H5File& f, const Dataset& d, const std::vector<T>& v) {
  if (d.dims.size() == 1)
    f.write_1d(d.path, v);
  else
    f.write_2d(d.path, v, std::size_t(d.dims[0]), std::size_t(d.dims[1]));
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0 && (s.size() == prefix.size() || s[prefix.size()] == '/');
}

}  // namespace detail

inline Model load_model(const std::string& path) {
  io::H5File f = io::H5File::open_read(path);
  Model m;
  detail::load_group(f, "/", m);
  return m;
}

// Throws io::FileError when the mutated model cannot be written (an attribute on a dropped
// object, say): the caller skips such an input.
inline void write_model(const std::string& path, const Model& m) {
  io::H5File f = io::H5File::create(path);
  for (const std::string& g : m.groups) f.create_group(g);
  for (const Dataset& d : m.datasets) {
    switch (d.kind) {
      case Kind::f64: detail::write_any(f, d, d.f); break;
      case Kind::i64: detail::write_any(f, d, d.i); break;
      case Kind::i32: detail::write_any(f, d, d.i32); break;
      case Kind::u64: detail::write_any(f, d, d.u); break;
      case Kind::str: f.write_strings(d.path, d.s); break;
    }
  }
  for (const Attr& a : m.attrs) {
    switch (a.kind) {
      case Kind::f64: f.write_attr(a.object, a.name, a.f); break;
      case Kind::i64: case Kind::i32: f.write_attr(a.object, a.name, a.i); break;
      case Kind::u64: f.write_attr(a.object, a.name, a.u); break;
      case Kind::str: f.write_attr(a.object, a.name, a.s); break;
    }
  }
  f.close();
}

// ---- the recipe -----------------------------------------------------------------------------------

// A value a reader must survive: NaN, +-inf, -1, 0, 1e300, 2^63, tiny, or 8 bytes of the input.
inline double pick_double(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return -1.0;
    case 4: return 0.0;
    case 5: return 1e300;
    case 6: return 9223372036854775808.0;  // 2^63
    case 7: return 5e-324;
    case 8: return -0.0;
    default: {
      const std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
  }
}

// An integer a reader must survive; `n` is the particle count (ids run 0 .. n-1).
inline std::uint64_t pick_bits(FuzzedDataProvider& in, std::uint64_t n) {
  switch (in.ConsumeIntegralInRange<int>(0, 8)) {
    case 0: return std::uint64_t(-1);              // -1
    case 1: return 0;
    case 2: return n;                              // one past the last id
    case 3: return n + 1;
    case 4: return std::uint64_t(1) << 63;         // 2^63 (INT64_MIN as signed)
    case 5: return (std::uint64_t(1) << 63) - 1;   // INT64_MAX
    case 6: return std::uint64_t(-5);              // -5
    case 7: return 1000000000000000ull;            // 1e15
    default: return in.ConsumeIntegral<std::uint64_t>();
  }
}

inline std::string pick_string(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 4)) {
    case 0: return "";
    case 1: return "sheardem-checkpoint";
    case 2: return "sheardem-snapshot";
    case 3: return "[system]\nn_particles = 4\n";
    default: return in.ConsumeRandomLengthString(64);
  }
}

namespace detail {

inline void set_value(Dataset& d, std::size_t k, FuzzedDataProvider& in, std::uint64_t n) {
  switch (d.kind) {
    case Kind::f64: d.f[k] = pick_double(in); break;
    case Kind::i64: d.i[k] = std::int64_t(pick_bits(in, n)); break;
    case Kind::i32: d.i32[k] = std::int32_t(pick_bits(in, n)); break;
    case Kind::u64: d.u[k] = pick_bits(in, n); break;
    case Kind::str: d.s[k] = pick_string(in); break;
  }
}

inline void set_attr(Attr& a, FuzzedDataProvider& in, std::uint64_t n) {
  switch (a.kind) {
    case Kind::f64: a.f = pick_double(in); break;
    case Kind::i64: case Kind::i32: a.i = std::int64_t(pick_bits(in, n)); break;
    case Kind::u64: a.u = pick_bits(in, n); break;
    case Kind::str: a.s = pick_string(in); break;
  }
}

// Every value as a double, the way a careless converter would carry them.
inline std::vector<double> as_doubles(const Dataset& d) {
  std::vector<double> out;
  switch (d.kind) {
    case Kind::f64: out = d.f; break;
    case Kind::i64: out.assign(d.i.begin(), d.i.end()); break;
    case Kind::i32: out.assign(d.i32.begin(), d.i32.end()); break;
    case Kind::u64: out.assign(d.u.begin(), d.u.end()); break;
    case Kind::str:
      for (const std::string& s : d.s) out.push_back(double(s.size()));
      break;
  }
  return out;
}

template <class T>
T saturate(double v) {
  if (!(v == v)) return T(0);
  if (v <= double(std::numeric_limits<T>::lowest())) return std::numeric_limits<T>::lowest();
  if (v >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return T(v);
}

// The same values stored as another kind.
inline void change_kind(Dataset& d, Kind to) {
  const std::vector<double> v = as_doubles(d);
  d.f.clear(); d.i.clear(); d.i32.clear(); d.u.clear(); d.s.clear();
  d.kind = to;
  for (double x : v) {
    switch (to) {
      case Kind::f64: d.f.push_back(x); break;
      case Kind::i64: d.i.push_back(saturate<std::int64_t>(x)); break;
      case Kind::i32: d.i32.push_back(saturate<std::int32_t>(x)); break;
      case Kind::u64: d.u.push_back(saturate<std::uint64_t>(x)); break;
      case Kind::str: d.s.push_back(std::to_string(x)); break;
    }
  }
}

// New length `len` (elements), padding with a copy of the last value (or zero).
inline void resize(Dataset& d, std::size_t len) {
  switch (d.kind) {
    case Kind::f64: d.f.resize(len, d.f.empty() ? 0.0 : d.f.back()); break;
    case Kind::i64: d.i.resize(len, d.i.empty() ? 0 : d.i.back()); break;
    case Kind::i32: d.i32.resize(len, d.i32.empty() ? 0 : d.i32.back()); break;
    case Kind::u64: d.u.resize(len, d.u.empty() ? 0 : d.u.back()); break;
    case Kind::str: d.s.resize(len); break;
  }
}

}  // namespace detail

// Applies 0 to 8 mutations that the input spells; `n` is the particle count of the valid file.
inline void mutate(Model& m, FuzzedDataProvider& in, std::uint64_t n) {
  const int count = in.ConsumeIntegralInRange<int>(0, 8);
  for (int c = 0; c < count && in.remaining_bytes() > 0; ++c) {
    const int op = in.ConsumeIntegralInRange<int>(0, 11);
    const auto pick = [&](std::size_t size) {
      return size == 0 ? 0 : in.ConsumeIntegralInRange<std::size_t>(0, size - 1);
    };
    if (m.datasets.empty() || m.attrs.empty()) return;
    Dataset& d = m.datasets[pick(m.datasets.size())];
    switch (op) {
      case 0:  // one value of a dataset
      case 1:
        if (d.size() > 0) detail::set_value(d, pick(d.size()), in, n);
        break;
      case 2:  // one attribute's value
        detail::set_attr(m.attrs[pick(m.attrs.size())], in, n);
        break;
      case 3: {  // drop a dataset (and its attributes)
        const std::string path = d.path;
        m.datasets.erase(m.datasets.begin() + (&d - m.datasets.data()));
        m.attrs.erase(std::remove_if(m.attrs.begin(), m.attrs.end(),
                                     [&](const Attr& a) { return a.object == path; }),
                      m.attrs.end());
        break;
      }
      case 4:  // drop an attribute
        m.attrs.erase(m.attrs.begin() + std::ptrdiff_t(pick(m.attrs.size())));
        break;
      case 5: {  // drop a group with all below it
        if (m.groups.empty()) break;
        const std::string g = m.groups[pick(m.groups.size())];
        auto below = [&](const std::string& p) { return detail::starts_with(p, g); };
        m.groups.erase(std::remove_if(m.groups.begin(), m.groups.end(), below), m.groups.end());
        m.datasets.erase(std::remove_if(m.datasets.begin(), m.datasets.end(),
                                        [&](const Dataset& x) { return below(x.path); }),
                         m.datasets.end());
        m.attrs.erase(std::remove_if(m.attrs.begin(), m.attrs.end(),
                                     [&](const Attr& a) { return below(a.object); }),
                      m.attrs.end());
        break;
      }
      case 6: {  // another length: 0, 1, one less, one more, double, or up to 64
        const std::size_t rows = d.dims[0];
        std::size_t len = 0;
        switch (in.ConsumeIntegralInRange<int>(0, 5)) {
          case 0: len = 0; break;
          case 1: len = 1; break;
          case 2: len = rows > 0 ? rows - 1 : 0; break;
          case 3: len = rows + 1; break;
          case 4: len = 2 * rows; break;
          default: len = in.ConsumeIntegralInRange<std::size_t>(0, 64);
        }
        const std::size_t cols = d.dims.size() == 2 ? d.dims[1] : 1;
        detail::resize(d, len * cols);
        d.dims[0] = len;
        break;
      }
      case 7: {  // another shape: rank 1 <-> rank 2, or other columns
        const std::size_t total = d.size();
        if (d.dims.size() == 1) {
          d.dims = {hsize_t(total), 1};
        } else if (in.ConsumeBool()) {
          d.dims = {hsize_t(total)};
        } else {
          const std::size_t cols = in.ConsumeIntegralInRange<std::size_t>(1, 4);
          detail::resize(d, std::size_t(d.dims[0]) * cols);
          d.dims[1] = cols;
        }
        break;
      }
      case 8:  // another stored type
        detail::change_kind(d, Kind(in.ConsumeIntegralInRange<int>(0, 4)));
        break;
      case 9: {  // another attribute type
        Attr& a = m.attrs[pick(m.attrs.size())];
        const Kind to = Kind(in.ConsumeIntegralInRange<int>(0, 4));
        const double v = a.kind == Kind::f64 ? a.f : a.kind == Kind::u64 ? double(a.u) : a.kind == Kind::str ? 0.0 : double(a.i);
        a.kind = to == Kind::i32 ? Kind::i64 : to;
        a.f = v;
        a.i = detail::saturate<std::int64_t>(v);
        a.u = detail::saturate<std::uint64_t>(v);
        a.s = std::to_string(v);
        break;
      }
      case 10: {  // a copy of one value onto another in the same dataset (a duplicated id, say)
        if (d.size() < 2) break;
        const std::size_t from = pick(d.size()), to = pick(d.size());
        switch (d.kind) {
          case Kind::f64: d.f[to] = d.f[from]; break;
          case Kind::i64: d.i[to] = d.i[from]; break;
          case Kind::i32: d.i32[to] = d.i32[from]; break;
          case Kind::u64: d.u[to] = d.u[from]; break;
          case Kind::str: d.s[to] = d.s[from]; break;
        }
        break;
      }
      default: {  // a copy of a dataset under a new name beside it (an extra accumulator, say)
        Dataset copy = d;
        const auto slash = copy.path.rfind('/');
        copy.path = copy.path.substr(0, slash + 1) + "extra" + std::to_string(c);
        m.datasets.push_back(std::move(copy));
        break;
      }
    }
  }
}

// The dataset or attribute of that path / name, or nullptr.
inline Dataset* find_dataset(Model& m, const std::string& path) {
  for (Dataset& d : m.datasets)
    if (d.path == path) return &d;
  return nullptr;
}
inline Attr* find_attr(Model& m, const std::string& object, const std::string& name) {
  for (Attr& a : m.attrs)
    if (a.object == object && a.name == name) return &a;
  return nullptr;
}

}  // namespace sheardem::fuzz
