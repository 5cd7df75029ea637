// `sheardem summary RUN_DIR [--from-strain S] [--to-strain S] [--json FILE]`: the observables of a
// run's timeseries.h5 as one JSON object, without Python: per column the mean over
// from <= strain <= to and its standard error from 10 consecutive block means (core/stats.hpp's
// block_mean, the rule of tools/sheardem_summary.py), the first and last value in that range, and
// the last row of the file. Stresses stay in the file's units (k_n is given beside them).
// scripts/gpu-check compares a GPU node's scene with the committed OpenMP one through it.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "core/stats.hpp"
#include "deck/deck.hpp"
#include "io/file_check.hpp"
#include "io/timeseries.hpp"

namespace sheardem::cli {

namespace {

struct SummaryArgs {
  std::string dir, json;
  double from = -std::numeric_limits<double>::infinity(), to = std::numeric_limits<double>::infinity();
};

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.17g}", x) : "null"; }

std::string summarise(const SummaryArgs& a) {
  const std::string path = a.dir + "/timeseries.h5";
  const io::TimeSeries ts = io::read_timeseries(path);
  if (ts.rows() == 0) throw io::FileError(path + ": no rows");
  const auto& strain = ts.column("strain");
  std::size_t first = 0;
  while (first < strain.size() && !(strain[first] >= a.from)) ++first;
  std::size_t end = first;
  while (end < strain.size() && strain[end] <= a.to) ++end;
  if (end == first)
    throw DeckError(fmt::format("summary: --from-strain {} --to-strain {}: no row of {} in that window; allowed: a "
                                "window that meets the file's strains, {} to {}",
                                a.from, a.to, path, strain.front(), strain.back()),
                    "--from-strain");
  std::string s = fmt::format("{{\n  \"file\": \"{}\",\n  \"rows\": {},\n  \"rows_used\": {},\n", path, ts.rows(),
                              end - first);
  s += fmt::format("  \"strain_range\": [{}, {}],\n", num(strain[first]), num(strain[end - 1]));
  const auto kn = ts.double_attrs.find("k_n");
  s += fmt::format("  \"k_n\": {},\n  \"columns\": {{", kn == ts.double_attrs.end() ? "null" : num(kn->second));
  for (std::size_t k = 0; k < ts.names.size(); ++k) {
    const auto& v = ts.columns[k];
    const MeanError m = block_mean(v, first, end - first);
    s += fmt::format("{}\n    \"{}\": {{\"mean\": {}, \"se\": {}, \"first\": {}, \"last\": {}, \"final\": {}}}",
                     k ? "," : "", ts.names[k], num(m.mean), num(m.error), num(v[first]), num(v[end - 1]),
                     num(v.back()));
  }
  return s + "\n  }\n}\n";
}

}  // namespace

Command add_summary_command(CLI::App& parent) {
  auto a = std::make_shared<SummaryArgs>();
  Command c;
  c.app = parent.add_subcommand("summary", "means and block errors of a run's time series (JSON)");
  c.app->add_option("run_dir", a->dir, "a run's output folder (holds timeseries.h5)")->required();
  c.app->add_option("--from-strain", a->from, "first strain of the averages (default: the first row)");
  c.app->add_option("--to-strain", a->to, "last strain of the averages (default: the last row)");
  c.app->add_option("--json", a->json, "write the JSON here (default: stdout)");
  c.run = [a] {
    const std::string text = summarise(*a);
    if (a->json.empty()) {
      std::fputs(text.c_str(), stdout);
      return 0;
    }
    std::ofstream out(a->json);
    out << text;
    if (!out) throw DeckError(fmt::format("summary --json {}: cannot write it", a->json), "--json");
    return 0;
  };
  return c;
}

}  // namespace sheardem::cli
