// `sheardem spectrum FILES... [--out F] [--grid N | --k-max K] [--tol T] [--method fast|exact]
//  [--rate R] [--mass M] [--strain-min A] [--strain-max B]`: E(k) of the nonaffine velocities
// of stored configurations (sheardem snapshots, LAMMPS text dumps), time-averaged over them,
// written to one HDF5 file (docs/spectrum.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "spectrum/input.hpp"
#include "spectrum/spectrum.hpp"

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
};

using Exec = Kokkos::DefaultExecutionSpace;
using DView = Kokkos::View<double*, Exec::memory_space>;

DView device_copy(const std::vector<double>& v) {
  DView d("sheardem::Spectrum::input", v.size());
  Kokkos::View<const double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(v.data(), v.size());
  Kokkos::deep_copy(d, h);
  return d;
}

int run_spectrum(const SpectrumArgs& a, const std::string& command_line) {
  using namespace sheardem::spectrum;
  std::unique_ptr<SpectrumAccumulator<Exec>> acc;
  int n = 0, grid = a.grid;
  double L = 0;
  int used = 0, skipped = 0;
  Options o;
  o.tolerance = a.tol;
  o.method = a.method == "exact" ? Method::exact : Method::fast;
  for (const auto& path : a.files) {
    std::vector<Frame> frames;
    if (is_hdf5(path)) {
      frames.push_back(read_sheardem_snapshot(path));
    } else {
      frames = read_lammps_dump(path);
      for (auto& f : frames) remove_mean_flow(f, std::isnan(a.rate) ? std::nullopt : std::optional<double>(a.rate));
    }
    for (const auto& f : frames) {
      if (f.strain >= 0 && ((a.strain_min >= 0 && f.strain < a.strain_min) ||
                            (a.strain_max >= 0 && f.strain > a.strain_max))) {
        ++skipped;
        continue;
      }
      if (!acc) {
        n = f.size();
        L = f.L;
        if (a.k_max > 0) grid = std::max(4, 2 * int(std::ceil(a.k_max * L / (2.0 * kPi))));
        if (grid < 4 || grid % 2) throw std::invalid_argument("--grid must be even and >= 4");
        o.grid = grid;
        acc = std::make_unique<SpectrumAccumulator<Exec>>(n, L, a.mass, o);
      }
      if (f.size() != n || std::fabs(f.L - L) > 1e-12 * L)
        throw std::invalid_argument(f.source + ": N = " + std::to_string(f.size()) + ", L = " +
                                    std::to_string(f.L) + " differ from the first file's N = " +
                                    std::to_string(n) + ", L = " + std::to_string(L));
      acc->sample(device_copy(f.x), device_copy(f.y), device_copy(f.vx), device_copy(f.vy), f.offset, f.strain);
      ++used;
      if (!a.quiet && f.strain < 0)
        std::fprintf(stderr, "%s: removed mean flow rate %.6g, uniform (%.3g, %.3g)\n", f.source.c_str(), f.rate,
                     f.mean_vx, f.mean_vy);
    }
  }
  if (!acc || used == 0) throw std::invalid_argument("no configuration in the strain window");
  acc->write(a.out, a.strain_min, a.strain_max, command_line);  // (summary computed again below: cheap)
  if (!a.quiet) {
    const auto& s = acc->statistics();
    std::printf("# sheardem spectrum: %d samples (%d skipped), N = %d, L = %.6g, grid %d, method %s", used, skipped,
                n, L, grid, a.method.c_str());
    if (o.method == Method::fast)
      std::printf(", tolerance %.1e, measured error %.2e", a.tol, s.max_error_estimate());
    std::printf("\n# T = m <|c|^2> / 2 = %.6g per particle; L^2 T = %.6g (the large-k plateau)", s.mean_temperature(),
                L * L * s.mean_temperature());
    const SpectrumSummary sum = s.summary();
    const auto& an = sum.anisotropy;
    const auto& er = sum.errors;
    std::printf("\n# anisotropy A (lattice-unbiased fit, shells >= 3): %.4f +- %.4f (fit %.4f, jackknife %.4f; "
                "knot-spacing systematic %.4f); shells >= 1: %.4f +- %.4f; equal-|n| cross-check (shells >= 5): "
                "%.4f +- %.4f; legacy 2<E cos4t>/<E> (biased): %.4f",
                an.index_j3.A, an.index_j3.se, an.index_j3_se_fit, an.index_j3_se_jackknife, an.systematic,
                an.index_j1.A, an.index_j1.se, an.cross_check.A, an.cross_check.se, an.legacy.A);
    std::printf("\n# errors: tau_int %.3g samples, n_eff %.3g, %d jackknife blocks of %.3g samples%s",
                er.tau_int, er.n_effective, er.groups, er.block_length,
                er.long_enough ? "" : " (shorter than 5 tau_int: fewer samples than 50 tau_int)");
    std::printf("\n# k  E(k)  E_se  A_j  A_j_se\n");
    for (int j = 0; j < s.shells(); ++j)
      std::printf("%.6g %.6g %.3g %.4f %.4f\n", 2.0 * kPi / L * (j + 1), sum.shells[j], sum.shells_se[j],
                  j < an.shells ? an.A[j] : 0.0, j < an.shells ? an.A_se[j] : 0.0);
    std::printf("# wrote %s\n", a.out.c_str());
  }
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
  c.run = [args] {
    std::string line = "sheardem spectrum";
    for (const auto& f : args->files) line += " " + f;
    try {
      if (!(args->tol > 0 && args->tol < 1)) throw std::invalid_argument("--tol must be in (0, 1)");
      if (!(args->mass > 0)) throw std::invalid_argument("--mass must be > 0");
      if (args->grid < 4 || args->grid % 2) throw std::invalid_argument("--grid must be even and >= 4");
      return run_spectrum(*args, line + " --grid " + std::to_string(args->grid) + " --method " + args->method);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sheardem spectrum: %s\n", e.what());
      return 2;
    }
  };
  return c;
}

}  // namespace sheardem::cli
