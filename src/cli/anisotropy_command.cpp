// `sheardem anisotropy FILE --map DATASET --kx DATASET --ky DATASET`: the spectrum stage's
// lattice-unbiased anisotropy (src/spectrum/anisotropy.hpp) of any 2D map on the lattice
// k = (2 pi / L) n, e.g. a theory.h5 E_l(k); one JSON object on stdout. The one estimator of the
// project: the plot tool calls this rather than fitting maps itself.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "io/file_check.hpp"
#include "io/hdf5_file.hpp"
#include "spectrum/anisotropy.hpp"

namespace sheardem::cli {

namespace {

struct AnisotropyArgs {
  std::string file, map = "/map/E", kx = "/grid/kx", ky = "/grid/ky";
  double knot_spacing = 1.0;
  std::vector<double> band_edges = {spectrum::kDefaultBandEdges[0], spectrum::kDefaultBandEdges[1]};
};

// Lattice indices n = k / dk of an axis (dk its smallest positive spacing); throws when the axis
// is not on a lattice that holds 0.
std::vector<int> lattice_of(const std::vector<double>& k, const std::string& file, const std::string& name) {
  if (k.size() < 2) throw io::FileError(file + ": " + name + ": fewer than 2 values");
  double dk = 0;
  for (std::size_t i = 1; i < k.size(); ++i) {
    const double d = std::fabs(k[i] - k[i - 1]);
    if (d > 0 && (dk == 0 || d < dk)) dk = d;
  }
  if (!(dk > 0)) throw io::FileError(file + ": " + name + ": no spacing");
  std::vector<int> n(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double x = k[i] / dk;
    n[i] = int(std::lround(x));
    if (std::fabs(x - n[i]) > 1e-6)
      throw io::FileError(fmt::format("{}: {}: value {} is not a multiple of the spacing {}", file, name, k[i], dk));
  }
  return n;
}

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : "NaN"; }

int run_anisotropy(const AnisotropyArgs& a) {
  const io::H5File f = io::H5File::open_read(a.file);
  const auto kx = f.read_1d<double>(a.kx), ky = f.read_1d<double>(a.ky);
  const auto shape = f.shape(a.map);
  if (shape.size() != 2 || shape[0] != kx.size() || shape[1] != ky.size())
    throw io::FileError(fmt::format("{}: {} must be a {} x {} map (the lengths of {} and {})", a.file, a.map,
                                            kx.size(), ky.size(), a.kx, a.ky));
  // a float32 map (docs/reproduction/data) is read as such and widened; any other type must be float64
  std::vector<double> E;
  if (f.dataset_kind(a.map) == io::AttrKind::floating && f.element_size(a.map) == 4) {
    const auto E32 = f.read_2d<float>(a.map, kx.size(), ky.size());
    E.assign(E32.begin(), E32.end());
  } else {
    E = f.read_2d<double>(a.map, kx.size(), ky.size());
  }
  const io::FileCheck check(a.file);
  check.finite(a.kx, kx);
  check.finite(a.ky, ky);
  // NaN marks a bin without a value (k = 0, a theory map where its construction is invalid) and is
  // skipped by the binning; an infinity is a broken file, and a map needs one value at least
  std::size_t values = 0;
  for (std::size_t i = 0; i < E.size(); ++i) {
    if (std::isinf(E[i])) check.fail_value(a.map, i, E[i], "finite, or NaN for a bin without a value");
    values += std::isfinite(E[i]) ? 1 : 0;
  }
  if (values == 0) check.fail(a.map, "no finite value");
  // the spectrum stage's mean Lees-Edwards shift of each row's k_y, when the file has it (as the stage fits)
  std::vector<double> shift;
  if (a.map == "/map/E" && f.exists("/grid/ky_shift_mean")) {
    shift = f.read_1d<double>("/grid/ky_shift_mean");
    if (shift.size() != kx.size()) shift.clear();
  }
  const auto map = spectrum::half_plane_bins(E, lattice_of(kx, a.file, a.kx), lattice_of(ky, a.file, a.ky), shift);
  spectrum::FitOptions o;
  o.knot_spacing = a.knot_spacing;
  const auto fit = spectrum::fit_anisotropy(map, o);
  const auto cross = spectrum::equal_radius_index(map, 5);
  const auto ks = spectrum::knot_systematic(map, fit.index_j3.A, o);
  double spacing = 0;
  for (std::size_t i = 1; i < kx.size(); ++i) {
    const double d = std::fabs(kx[i] - kx[i - 1]);
    if (d > 0 && (spacing == 0 || d < spacing)) spacing = d;
  }
  // the bands (anisotropy.hpp): index, the fit's se, the knot systematic; then the anisotropy length
  const auto bands = spectrum::standard_bands(a.band_edges[0], a.band_edges[1], spacing, fit.shells);
  std::string band_json;
  for (const auto& b : bands) {
    const auto i = spectrum::band_index(fit, b);
    const double syst = b.empty() ? std::nan("") : ks.of(fit, [&](const spectrum::AnisotropyFit& g) {
      return spectrum::band_index(g, b).A;
    });
    band_json += fmt::format("{}\"{}\": {{\"A\": {}, \"A_se\": {}, \"systematic\": {}, \"k_min\": {}, \"k_max\": {}, "
                             "\"shells\": [{}, {}]}}",
                             band_json.empty() ? "" : ", ", b.name, num(i.A), num(i.se), num(syst), num(b.k_min),
                             num(std::isfinite(b.k_max) ? b.k_max : fit.shells * spacing), b.first, b.last);
  }
  const double k_half = spectrum::anisotropy_half_k(fit, bands[1], spacing);
  const double k_half_syst =
      ks.of(fit, [&](const spectrum::AnisotropyFit& g) { return spectrum::anisotropy_half_k(g, bands[1], spacing); });
  std::string shells;
  for (int j = 1; j <= fit.shells; ++j)
    shells += fmt::format("{}{{\"j\": {}, \"k\": {}, \"A\": {}, \"A_se\": {}}}", j > 1 ? ", " : "", j,
                          num(j * spacing), num(fit.A[j - 1]), num(fit.A_se[j - 1]));
  std::printf(
      "{\"file\": \"%s\", \"map\": \"%s\", \"method\": \"spline-log-fit\", \"knot_spacing\": %s, \"n_bins\": %d, "
      "\"shells\": [%s], \"bands\": {%s}, \"k_half\": %s, \"k_half_systematic\": %s, \"index_j1\": {\"A\": %s, \"se\": %s}, \"index_j3\": {\"A\": %s, \"se\": %s}, "
      "\"index_j3_h07\": %s, \"index_j3_h14\": %s, \"systematic\": %s, \"cross_check\": {\"A\": %s, \"se\": %s}, "
      "\"converged\": %s}\n",
      a.file.c_str(), a.map.c_str(), num(a.knot_spacing).c_str(), fit.n_bins, shells.c_str(), band_json.c_str(),
      num(k_half).c_str(), num(k_half_syst).c_str(),
      num(fit.index_j1.A).c_str(), num(fit.index_j1.se).c_str(), num(fit.index_j3.A).c_str(),
      num(fit.index_j3.se).c_str(), num(ks.index_h07).c_str(), num(ks.index_h14).c_str(), num(ks.systematic).c_str(),
      num(cross.A).c_str(), num(cross.se).c_str(), fit.converged ? "true" : "false");
  return 0;
}

}  // namespace

Command add_anisotropy_command(CLI::App& parent) {
  auto args = std::make_shared<AnisotropyArgs>();
  Command c;
  c.app = parent.add_subcommand("anisotropy", "lattice-unbiased cos 4 theta anisotropy of a 2D map E(k) (JSON)");
  c.app->add_option("file", args->file, "HDF5 file holding the map")->required();
  c.app->add_option("--map", args->map, "the map dataset, [len(kx)][len(ky)] (default /map/E)");
  c.app->add_option("--kx", args->kx, "its k_x axis (default /grid/kx)");
  c.app->add_option("--ky", args->ky, "its k_y axis (default /grid/ky)");
  c.app->add_option("--knot-spacing", args->knot_spacing, "spline knot spacing in ln|n| (default 1)");
  c.app->add_option("--band-edges", args->band_edges, "two k d_m edges e0 e1 of the bands (default 0.5 1.5)")
      ->expected(2);
  c.run = [args] {
    try {
      if (!(args->knot_spacing > 0) || !(args->knot_spacing <= 10))
        throw std::invalid_argument(fmt::format("--knot-spacing = {}: allowed 0 < h <= 10", args->knot_spacing));
      static_cast<void>(spectrum::standard_bands(args->band_edges[0], args->band_edges[1], 1.0, 1));
      return run_anisotropy(*args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sheardem anisotropy: %s\n", e.what());
      return 2;
    }
  };
  return c;
}

}  // namespace sheardem::cli
