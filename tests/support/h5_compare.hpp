// Compare two HDF5 files object by object with the io layer: the same groups, datasets (shape,
// class, every value) and attributes (kind, every value). Floats equal bit for bit when
// rel_tol = 0, else within rel_tol of the dataset's largest magnitude (so round-off residues of
// values that cancel to ~0 compare by the scale of their dataset; NaN equals NaN); `loose` gives
// objects ("/samples/error_estimate", "/@error_estimate") or whole groups ("/anisotropy/") a
// tolerance of their own. The scale is at least 1e-9: a one-value dataset whose value is a
// rounding residue (a band's jackknife se of 2e-13 where the band's A is pinned) is compared
// at rel_tol x 1e-9, not relative to itself. `floors` raises that least scale for objects or groups
// whose values have a unit of their own (an anisotropy fitted to a step of 1e-6 in units of A: scale
// 1, so a jackknife se of 2e-13 or a systematic of 5e-6 compares to 1e-6 absolute). Returns the
// differences, one line each (empty: equal), and counts what it compared.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"

namespace sheardem::test {

struct H5Comparison {
  std::vector<std::string> differences;
  int datasets = 0, attributes = 0;
  std::size_t values = 0;
  bool equal() const { return differences.empty(); }
  std::string report() const {
    std::string s;
    for (const auto& d : differences) s += d + "\n";
    return s;
  }
};

namespace detail {

using Tolerances = std::map<std::string, double>;

inline bool same_double(double a, double b, double rel_tol, double scale) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (rel_tol == 0) return std::memcmp(&a, &b, sizeof a) == 0;  // bit for bit (+0 != -0)
  return a == b || std::abs(a - b) <= rel_tol * scale;
}

// An object's own tolerance, else that of a group it lies in (a key ending in "/"), else tol.
inline double tolerance_of(const Tolerances& loose, const std::string& object, double tol) {
  const auto it = loose.find(object);
  if (it != loose.end()) return it->second;
  for (const auto& [key, t] : loose)
    if (!key.empty() && key.back() == '/' && object.rfind(key, 0) == 0) return t;
  return tol;
}

inline std::string g17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

inline std::string path_of(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

template <class T>
std::vector<T> read_any(const io::H5File& f, const std::string& d, const std::vector<hsize_t>& shape) {
  if (shape.size() == 1) return f.read_1d<T>(d);
  return f.read_2d<T>(d, shape[0], shape[1]);
}

inline void compare_attrs(const io::H5File& a, const io::H5File& b, const std::string& obj, double tol,
                          const Tolerances& loose, const Tolerances& floors, H5Comparison& out) {
  const auto na = a.attr_names(obj), nb = b.attr_names(obj);
  if (na != nb) {
    out.differences.push_back(obj + ": different attribute names");
    return;
  }
  for (const auto& n : na) {
    ++out.attributes;
    const std::string where = obj + "@" + n;
    const auto ka = a.attr_kind(obj, n), kb = b.attr_kind(obj, n);
    if (ka != kb) {
      out.differences.push_back(where + ": different kinds");
    } else if (ka == io::AttrKind::floating) {
      const double x = a.read_attr<double>(obj, n), y = b.read_attr<double>(obj, n);
      if (!same_double(x, y, tolerance_of(loose, where, tol),
                       std::max({std::abs(x), std::abs(y), tolerance_of(floors, where, 0.0)})))
        out.differences.push_back(where + ": " + g17(x) + " != " + g17(y));
    } else if (ka == io::AttrKind::integer) {
      if (a.read_attr<std::int64_t>(obj, n) != b.read_attr<std::int64_t>(obj, n))
        out.differences.push_back(where + ": integers differ");
    } else if (ka == io::AttrKind::string) {
      if (a.read_string_attr(obj, n) != b.read_string_attr(obj, n))
        out.differences.push_back(where + ": strings differ");
    } else {
      out.differences.push_back(where + ": attribute of a kind this comparison does not read");
    }
  }
}

inline void compare_group(const io::H5File& a, const io::H5File& b, const std::string& group, double tol,
                          const Tolerances& loose, const Tolerances& floors, H5Comparison& out) {
  compare_attrs(a, b, group, tol, loose, floors, out);
  const auto ca = a.children(group), cb = b.children(group);
  if (ca != cb) {
    std::string la, lb;
    for (const auto& c : ca) la += " " + c;
    for (const auto& c : cb) lb += " " + c;
    out.differences.push_back(group + ": children differ:" + la + " vs" + lb);
    return;
  }
  for (const auto& c : ca) {
    const std::string p = path_of(group, c);
    const bool da = a.is_dataset(p), db = b.is_dataset(p);
    if (da != db) {
      out.differences.push_back(p + ": a dataset in one file, a group in the other");
      continue;
    }
    if (!da) {
      compare_group(a, b, p, tol, loose, floors, out);
      continue;
    }
    ++out.datasets;
    compare_attrs(a, b, p, tol, loose, floors, out);
    const auto sa = a.shape(p), sb = b.shape(p);
    const auto ka = a.dataset_kind(p), kb = b.dataset_kind(p);
    if (sa != sb || ka != kb) {
      out.differences.push_back(p + ": different shape or type");
      continue;
    }
    if (sa.empty() || sa.size() > 2) {
      out.differences.push_back(p + ": rank " + std::to_string(sa.size()) + " not compared");
      continue;
    }
    if (ka == io::AttrKind::floating) {
      const auto x = read_any<double>(a, p, sa), y = read_any<double>(b, p, sb);
      out.values += x.size();
      double scale = std::max(1e-9, tolerance_of(floors, p, 0.0));
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::isfinite(x[i]) && std::isfinite(y[i])) scale = std::max({scale, std::abs(x[i]), std::abs(y[i])});
      const double t = tolerance_of(loose, p, tol);
      std::size_t bad = 0, first = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!same_double(x[i], y[i], t, scale) && bad++ == 0) first = i;
      if (bad)
        out.differences.push_back(p + ": " + std::to_string(bad) + " of " + std::to_string(x.size()) +
                                  " values differ, first at " + std::to_string(first) + ": " +
                                  g17(x[first]) + " vs " + g17(y[first]));
    } else if (ka == io::AttrKind::integer) {
      std::vector<std::int64_t> x, y;
      try {
        x = read_any<std::int64_t>(a, p, sa);
        y = read_any<std::int64_t>(b, p, sb);
      } catch (const std::exception&) {  // unsigned
        const auto ux = read_any<std::uint64_t>(a, p, sa), uy = read_any<std::uint64_t>(b, p, sb);
        x.assign(ux.begin(), ux.end());
        y.assign(uy.begin(), uy.end());
      }
      out.values += x.size();
      if (x != y) out.differences.push_back(p + ": integer values differ");
    } else {
      out.differences.push_back(p + ": dataset of a type this comparison does not read");
    }
  }
}

}  // namespace detail

inline H5Comparison compare_h5(const std::string& file_a, const std::string& file_b, double rel_tol = 0,
                               const detail::Tolerances& loose = {}, const detail::Tolerances& floors = {}) {
  const io::H5File a = io::H5File::open_read(file_a);
  const io::H5File b = io::H5File::open_read(file_b);
  H5Comparison out;
  detail::compare_group(a, b, "/", rel_tol, loose, floors, out);
  return out;
}

}  // namespace sheardem::test
