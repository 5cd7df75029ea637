#include "io/timeseries.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <cstdint>
#include <set>
#include <stdexcept>

#include "io/atomic_write.hpp"
#include "io/file_check.hpp"
#include "io/format_check.hpp"

namespace sheardem::io {
namespace {

// Root attributes the file format itself uses; user attributes may not shadow them.
const std::set<std::string> kReserved = {"format", "format_version", "n_rows", "columns",
                                         "writer"};

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? "," : "") + names[k];
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t start = 0;
  for (std::size_t comma; (comma = s.find(',', start)) != std::string::npos; start = comma + 1)
    out.push_back(s.substr(start, comma - start));
  out.push_back(s.substr(start));
  return out;
}

void validate(const TimeSeries& ts) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("time series: " + what); };
  if (ts.names.size() != ts.columns.size())
    bad(fmt::format("{} names for {} columns", ts.names.size(), ts.columns.size()));
  std::set<std::string> seen;
  for (std::size_t k = 0; k < ts.names.size(); ++k) {
    const std::string& n = ts.names[k];
    if (n.empty() || n == "." || n.find_first_of("/,") != std::string::npos)
      bad("invalid column name '" + n + "' (empty, '.', or contains '/' or ',')");
    if (!seen.insert(n).second) bad("duplicate column name '" + n + "'");
    if (ts.columns[k].size() != ts.rows())
      bad(fmt::format("column '{}' has {} rows, '{}' has {}", n, ts.columns[k].size(),
                      ts.names.front(), ts.rows()));
  }
  for (const auto& [name, value] : ts.string_attrs)
    if (kReserved.count(name) || ts.double_attrs.count(name))
      bad("attribute name '" + name + "' is reserved or used twice");
  for (const auto& [name, value] : ts.double_attrs)
    if (kReserved.count(name)) bad("attribute name '" + name + "' is reserved");
}

}  // namespace

TimeSeries::TimeSeries(std::vector<std::string> column_names)
    : names(std::move(column_names)), columns(names.size()) {}

void TimeSeries::add_row(const std::vector<double>& row) {
  if (row.size() != names.size())
    throw std::invalid_argument(
        fmt::format("time series: row of {} values for {} columns", row.size(), names.size()));
  if (columns.size() != names.size()) columns.resize(names.size());
  for (std::size_t k = 0; k < row.size(); ++k) columns[k].push_back(row[k]);
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns.at(k);
  throw std::out_of_range("time series: no column '" + name + "'");
}

void write_timeseries(const std::string& path, const TimeSeries& ts) {
  validate(ts);
  write_hdf5_atomically(path, [&](H5File& f) {
    write_format_attrs(f, kTimeSeriesFormat, kTimeSeriesFormatVersion);
    f.write_attr("/", "n_rows", static_cast<std::int64_t>(ts.rows()));
    f.write_attr("/", "columns", join(ts.names));
    f.create_group("/timeseries");
    for (std::size_t k = 0; k < ts.names.size(); ++k)
      f.write_1d("/timeseries/" + ts.names[k], ts.columns[k]);
    for (const auto& [name, value] : ts.string_attrs) f.write_attr("/", name, value);
    for (const auto& [name, value] : ts.double_attrs) f.write_attr("/", name, value);
  });
}

TimeSeries read_timeseries(const std::string& path) {
  H5File f = H5File::open_read(path);
  check_format(f, kTimeSeriesFormat, kTimeSeriesFormatVersion);
  const auto n_rows = f.read_attr<std::int64_t>("/", "n_rows");
  if (n_rows < 0) hdf5_fail(path, "/@n_rows", fmt::format("negative ({})", n_rows));
  TimeSeries ts(split(f.read_string_attr("/", "columns")));
  for (std::size_t k = 0; k < ts.names.size(); ++k)
    ts.columns[k] =
        f.read_1d<double>("/timeseries/" + ts.names[k], static_cast<std::size_t>(n_rows));
  // The clock columns, where present (a run's series has both; a restart checks its columns):
  // finite and in order. The others may hold NaN (sigma_xy / p of a state without contacts).
  const FileCheck check(path);
  for (std::size_t k = 0; k < ts.names.size(); ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (ts.names[j] == ts.names[k]) check.fail("/@columns", fmt::format("column '{}' appears twice", ts.names[k]));
  for (const char* name : {"step", "strain"}) {
    const auto it = std::find(ts.names.begin(), ts.names.end(), name);
    if (it == ts.names.end()) continue;
    const auto& c = ts.columns[std::size_t(it - ts.names.begin())];
    const std::string field = std::string("/timeseries/") + name;
    check.finite(field, c);
    for (std::size_t r = 1; r < c.size(); ++r)
      if (c[r] < c[r - 1])
        check.fail(fmt::format("{}[{}]", field, r), fmt::format("{} after {}: the rows must be in order", c[r], c[r - 1]));
  }
  for (const std::string& name : f.attr_names("/")) {
    if (kReserved.count(name)) continue;
    switch (f.attr_kind("/", name)) {
      case AttrKind::string: ts.string_attrs[name] = f.read_string_attr("/", name); break;
      case AttrKind::floating: ts.double_attrs[name] = f.read_attr<double>("/", name); break;
      default: break;  // not written by sheardem; ignored
    }
  }
  return ts;
}

}  // namespace sheardem::io
