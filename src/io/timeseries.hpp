// timeseries.h5: the scalar observables of a run, one column per quantity. The simulator keeps
// the whole series in memory and rewrites the file atomically at every checkpoint, so a kill
// loses at most the rows since the last checkpoint (and never corrupts the file).
// Layout: docs/output-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sheardem::io {

inline constexpr const char* kTimeSeriesFormat = "sheardem-timeseries";
inline constexpr std::int64_t kTimeSeriesFormatVersion = 1;

struct TimeSeries {
  std::vector<std::string> names;             // column names, in file order
  std::vector<std::vector<double>> columns;   // columns[k]: the rows() values of names[k]
  std::map<std::string, std::string> string_attrs;  // root attributes (units, deck, ...)
  std::map<std::string, double> double_attrs;

  TimeSeries() = default;
  explicit TimeSeries(std::vector<std::string> column_names);
  void add_row(const std::vector<double>& row);  // one value per column; throws otherwise
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  const std::vector<double>& column(const std::string& name) const;  // throws if unknown
};

// Atomic rewrite of the whole file. Throws std::invalid_argument for an inconsistent series
// (ragged columns, empty/duplicate names or names with '/' or ',', reserved attribute names).
void write_timeseries(const std::string& path, const TimeSeries& ts);
TimeSeries read_timeseries(const std::string& path);

}  // namespace sheardem::io
