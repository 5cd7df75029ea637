#include "spectrum/from_files.hpp"

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/constants.hpp"
#include "core/spectrum_grid.hpp"
#include "io/file_check.hpp"
#include "spectrum/input.hpp"

namespace sheardem::spectrum {

namespace {

using Exec = Kokkos::DefaultExecutionSpace;
using DView = Kokkos::View<double*, Exec::memory_space>;

DView device_copy(const std::vector<double>& v) {
  DView d("sheardem::Spectrum::input", v.size());
  Kokkos::View<const double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(v.data(), v.size());
  Kokkos::deep_copy(d, h);
  return d;
}

std::vector<Frame> read_frames(const std::string& path, std::optional<double> rate) {
  // an input must be a regular file: a FIFO would block the open, a directory reads as empty
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw io::FileError(path + ": no such file");
  if (!std::filesystem::is_regular_file(st))
    throw io::FileError(path + (std::filesystem::is_directory(st) ? ": a directory" : ": not a regular file (a FIFO or device?)") +
                        ", not a snapshot or LAMMPS dump");
  if (is_hdf5(path)) return {read_sheardem_snapshot(path)};
  std::vector<Frame> frames = read_lammps_dump(path);
  for (auto& f : frames) remove_mean_flow(f, rate);
  return frames;
}

bool outside_window(const FilesRequest& r, const Frame& f) {
  return f.strain >= 0 && ((r.strain_min >= 0 && f.strain < r.strain_min) ||
                           (r.strain_max >= 0 && f.strain > r.strain_max));
}

// The grid of the first frame's box: --k-max's, else --grid.
int grid_of(const FilesRequest& r, double L) {
  int grid = r.grid;
  if (r.k_max > 0) {
    const double g = grid_for_k_max(r.k_max, L);
    if (!(g <= kMaxGrid))
      throw std::invalid_argument("--k-max " + std::to_string(r.k_max) + " needs a grid of " + std::to_string(g) +
                                  " > " + std::to_string(kMaxGrid) + " points per axis");
    grid = int(g);
  }
  if (grid < 4 || grid % 2 || grid > kMaxGrid)  // the deck's cap (spectrum.grid) for the command line too
    throw std::invalid_argument("--grid " + std::to_string(grid) + ": allowed an even integer in [4, " +
                                std::to_string(kMaxGrid) + "]");
  return grid;
}

}  // namespace

FilesResult spectrum_from_files(const FilesRequest& r) {
  FilesResult res;
  std::unique_ptr<SpectrumAccumulator<Exec>> acc;
  for (const auto& path : r.files) {
    for (const auto& f : read_frames(path, r.rate)) {
      if (outside_window(r, f)) {
        ++res.skipped;
        continue;
      }
      if (!acc) {
        res.n = f.size();
        res.L = f.L;
        res.grid = grid_of(r, f.L);
        Options o;
        o.tolerance = r.tolerance;
        o.method = r.method;
        o.grid = res.grid;
        o.band_edges[0] = r.band_edges[0];
        o.band_edges[1] = r.band_edges[1];
        const double mass = r.field == "density" ? 2.0 / (f.L * f.L) : r.mass;  // E(k) = S(k): from_files.hpp
        acc = std::make_unique<SpectrumAccumulator<Exec>>(res.n, res.L, mass, o);
      }
      if (f.size() != res.n || std::fabs(f.L - res.L) > 1e-12 * res.L)
        throw std::invalid_argument(f.source + ": N = " + std::to_string(f.size()) + ", L = " +
                                    std::to_string(f.L) + " differ from the first file's N = " +
                                    std::to_string(res.n) + ", L = " + std::to_string(res.L));
      if (r.field == "density") {
        acc->sample(device_copy(f.x), device_copy(f.y), device_copy(std::vector<double>(f.x.size(), 1.0)),
                    device_copy(std::vector<double>(f.x.size(), 0.0)), f.offset, f.strain);
      } else {
        acc->sample(device_copy(f.x), device_copy(f.y), device_copy(f.vx), device_copy(f.vy), f.offset, f.strain);
      }
      ++res.used;
      if (!r.quiet && f.strain < 0)
        std::fprintf(stderr, "%s: removed mean flow rate %.6g, uniform (%.3g, %.3g)\n", f.source.c_str(), f.rate,
                     f.mean_vx, f.mean_vy);
    }
  }
  if (!acc || res.used == 0) throw std::invalid_argument("no configuration in the strain window");
  acc->write(r.out, r.strain_min, r.strain_max, r.source, r.field);
  res.statistics = acc->statistics();
  return res;
}

void print_spectrum_report(std::FILE* out, const FilesRequest& r, const FilesResult& res) {
  const SpectrumStatistics& s = *res.statistics;
  const double L = res.L;
  const bool fast = r.method == Method::fast;
  std::fprintf(out, "# sheardem spectrum: %d samples (%d skipped), N = %d, L = %.6g, grid %d, method %s", res.used,
               res.skipped, res.n, L, res.grid, fast ? "fast" : "exact");
  if (fast) std::fprintf(out, ", tolerance %.1e, measured error %.2e", r.tolerance, s.max_error_estimate());
  if (r.field == "density")
    std::fprintf(out, "\n# field: density; the map and shells below are S(k) = |sum exp(-i k.r)|^2 / N (no temperature)");
  else
    std::fprintf(out, "\n# T = m <|c|^2> / 2 = %.6g per particle; L^2 T = %.6g (the large-k plateau)",
                 s.mean_temperature(), L * L * s.mean_temperature());
  const SpectrumSummary sum = s.summary();  // computed again after write(): cheap
  const auto& an = sum.anisotropy;
  const auto& er = sum.errors;
  std::fprintf(out, "\n# anisotropy by band (cos 4 theta amplitude of E(k), lattice-unbiased fit; k in 1/d_m):");
  for (const auto& b : an.bands)
    std::fprintf(out, "\n#   %-5s k %.3g-%.3g (shells %d-%d): A = %.4f +- %.4f (fit %.4f, jackknife %.4f; knot systematic %.4f)",
                 b.band.name.c_str(), b.band.k_min, std::isfinite(b.band.k_max) ? b.band.k_max : 2.0 * kPi / L * an.shells,
                 b.band.first, b.band.last, b.index.A, b.index.se, b.se_fit, b.se_jackknife, b.systematic);
  std::fprintf(out, "\n# anisotropy length: A(k) falls to half the large band's at k_half = %.4g +- %.2g (knot systematic %.2g)",
               an.k_half.A, an.k_half.se, an.k_half_systematic);
  std::fprintf(out,
               "\n# grain-weighted index (all shells >= 3, weights 1/var: dominated by large k): %.4f +- %.4f (fit %.4f, jackknife %.4f; "
               "knot-spacing systematic %.4f); shells >= 1: %.4f +- %.4f; equal-|n| cross-check (shells >= 5): "
               "%.4f +- %.4f; legacy 2<E cos4t>/<E> (biased): %.4f",
               an.index_j3.A, an.index_j3.se, an.index_j3_se_fit, an.index_j3_se_jackknife, an.systematic,
               an.index_j1.A, an.index_j1.se, an.cross_check.A, an.cross_check.se, an.legacy.A);
  std::fprintf(out, "\n# errors: tau_int %.3g samples, n_eff %.3g, %d jackknife blocks of %.3g samples%s",
               er.tau_int, er.n_effective, er.groups, er.block_length,
               er.long_enough ? "" : " (shorter than 5 tau_int: fewer samples than 50 tau_int)");
  std::fprintf(out, "\n# k  E(k)  E_se  A_j  A_j_se\n");
  for (int j = 0; j < s.shells(); ++j)
    std::fprintf(out, "%.6g %.6g %.3g %.4f %.4f\n", 2.0 * kPi / L * (j + 1), sum.shells[j], sum.shells_se[j],
                 j < an.shells ? an.A[j] : 0.0, j < an.shells ? an.A_se[j] : 0.0);
  std::fprintf(out, "# wrote %s\n", r.out.c_str());
}

}  // namespace sheardem::spectrum
