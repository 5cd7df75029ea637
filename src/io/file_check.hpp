// Files the project reads back (checkpoints, snapshots, spectra, time series, dumps) are checked
// like decks: a failure is a FileError "<file>: <dataset or attribute>[index]: <value> <problem>
// (allowed: <range>)", which the command line turns into exit 2, never a crash, a bare std::
// exception text or a NaN run. hdf5_fail (hdf5_file.hpp) throws it too.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sheardem::io {

struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The checks of one file's contents; every failure names the file and the field.
class FileCheck {
 public:
  explicit FileCheck(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const;
  // "<field>[index] = value: <what> (allowed: <allowed>)"
  [[noreturn]] void fail_value(const std::string& field, std::size_t index, double value,
                               const std::string& allowed) const;
  [[noreturn]] void fail_value(const std::string& field, double value, const std::string& allowed) const;

  void finite(const std::string& field, double v) const {
    if (!std::isfinite(v)) fail_value(field, v, "finite");
  }
  template <class T>
  void finite(const std::string& field, const std::vector<T>& v) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(double(v[i]))) fail_value(field, i, double(v[i]), "finite");
  }
  // lo <= v <= hi (finite)
  void in_range(const std::string& field, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi)) fail_value(field, v, range(lo, hi));
  }
  template <class T>
  void in_range(const std::string& field, const std::vector<T>& v, double lo, double hi) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(double(v[i]) >= lo && double(v[i]) <= hi)) fail_value(field, i, double(v[i]), range(lo, hi));
  }
  // 0 < v < inf
  void positive(const std::string& field, double v) const {
    if (!(v > 0 && std::isfinite(v))) fail_value(field, v, "finite and > 0");
  }
  template <class T>
  void positive(const std::string& field, const std::vector<T>& v) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(double(v[i]) > 0 && std::isfinite(double(v[i])))) fail_value(field, i, double(v[i]), "finite and > 0");
  }

 private:
  static std::string range(double lo, double hi);
  std::string file_;
};

}  // namespace sheardem::io
