// `sheardem spectrum FILES... [--out F] [--grid N | --k-max K] [--tol T] [--method fast|exact]
//  [--rate R] [--mass M] [--strain-min A] [--strain-max B] [--band-edges E0 E1] [--field velocity|density]`:
//  E(k) of the nonaffine velocities (or, with --field density, the static structure factor S(k))
// of stored configurations (sheardem snapshots, LAMMPS text dumps), time-averaged over them,
// written to one HDF5 file (docs/spectrum.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "core/spectrum_grid.hpp"
#include "spectrum/from_files.hpp"

namespace sheardem::cli {

namespace {

struct SpectrumArgs {
  std::vector<std::string> files;
  std::string out = "spectrum.h5";
  int grid = 64;
  double k_max = 0;
  double tol = 1e-6;
  std::string method = "fast";
  double rate = std::nan("");
  double mass = 1.0;
  double strain_min = -1, strain_max = -1;
  bool quiet = false;
  std::vector<double> band_edges = {0.5, 1.5};
  std::string field = "velocity";
};

// The options as the stage's request (the parsing is here, the stage is src/spectrum/from_files).
int run_spectrum(const SpectrumArgs& a, const std::string& command_line) {
  spectrum::FilesRequest r;
  r.files = a.files;
  r.out = a.out;
  r.grid = a.grid;
  r.k_max = a.k_max;
  r.tolerance = a.tol;
  r.method = a.method == "exact" ? spectrum::Method::exact : spectrum::Method::fast;
  if (!std::isnan(a.rate)) r.rate = a.rate;
  r.mass = a.mass;
  r.strain_min = a.strain_min;
  r.strain_max = a.strain_max;
  r.source = command_line;
  r.quiet = a.quiet;
  r.band_edges[0] = a.band_edges[0];
  r.band_edges[1] = a.band_edges[1];
  r.field = a.field;
  const spectrum::FilesResult res = spectrum::spectrum_from_files(r);
  if (!a.quiet) spectrum::print_spectrum_report(stdout, r, res);
  return 0;
}

}  // namespace

Command add_spectrum_command(CLI::App& parent) {
  auto args = std::make_shared<SpectrumArgs>();
  Command c;
  c.app = parent.add_subcommand("spectrum", "E(k) of nonaffine velocities from snapshots or LAMMPS dumps");
  c.app->add_option("files", args->files, "sheardem snapshot_*.h5 or LAMMPS text dumps")->required();
  c.app->add_option("--out", args->out, "output HDF5 file (default spectrum.h5)");
  c.app->add_option("--grid", args->grid, "k-grid points per axis, even (default 64)");
  c.app->add_option("--k-max", args->k_max, "largest |k_x|, |k_y| instead of --grid");
  c.app->add_option("--tol", args->tol, "requested relative error of the fast path (default 1e-6)");
  c.app->add_option("--method", args->method, "fast (NUFFT) or exact (direct sum)")
      ->check(CLI::IsMember({"fast", "exact"}));
  c.app->add_option("--rate", args->rate, "LAMMPS: shear rate of the mean flow (default: fitted)");
  c.app->add_option("--mass", args->mass, "particle mass (default 1)");
  c.app->add_option("--strain-min", args->strain_min, "skip snapshots below this strain");
  c.app->add_option("--strain-max", args->strain_max, "skip snapshots above this strain");
  c.app->add_flag("--quiet", args->quiet, "no table on stdout");
  c.app->add_option("--band-edges", args->band_edges, "two k d_m edges e0 e1 of the anisotropy bands (default 0.5 1.5)")
      ->expected(2);
  c.app->add_option("--field", args->field,
                    "velocity: E(k) of the nonaffine velocities (default); density: the static structure factor S(k)")
      ->check(CLI::IsMember({"velocity", "density"}));
  c.run = [args] {
    std::string line = "sheardem spectrum";
    for (const auto& f : args->files) line += " " + f;
    try {
      if (!(args->tol > 0 && args->tol < 1)) throw std::invalid_argument("--tol must be in (0, 1)");
      if (!(args->mass > 0)) throw std::invalid_argument("--mass must be > 0");
      if (args->grid < 4 || args->grid % 2 || args->grid > spectrum::kMaxGrid)  // the deck's cap too
        throw std::invalid_argument(fmt::format("--grid {}: allowed an even integer in [4, {}]", args->grid,
                                                spectrum::kMaxGrid));
      static_cast<void>(spectrum::standard_bands(args->band_edges[0], args->band_edges[1], 1.0, 1));  // --band-edges
      const std::string grid = args->k_max > 0 ? " --k-max " + fmt::format("{}", args->k_max)
                                                : " --grid " + std::to_string(args->grid);
      return run_spectrum(*args, line + grid + " --method " + args->method +
                                     " --field " + args->field);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sheardem spectrum: %s\n", e.what());
      return 2;
    }
  };
  return c;
}

}  // namespace sheardem::cli
