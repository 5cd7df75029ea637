// The spectrum stage on stored configurations (`sheardem spectrum`, docs/spectrum.md): every frame
// of sheardem snapshots and LAMMPS text dumps inside a strain window, sampled in file order into one
// accumulator and written to one HDF5 file. The CLI parses options into FilesRequest; this does the rest.
#pragma once
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "spectrum/spectrum.hpp"

namespace sheardem::spectrum {

struct FilesRequest {
  std::vector<std::string> files;      // snapshot_*.h5 or LAMMPS text dumps, in sampling order
  std::string out = "spectrum.h5";
  int grid = 64;                       // points per axis, even, >= 4
  double k_max = 0;                    // > 0: the grid of grid_for_k_max(k_max, L) instead
  double tolerance = 1e-6;             // fast path's requested relative error
  Method method = Method::fast;
  std::optional<double> rate;          // LAMMPS: the mean flow's shear rate (none: fitted)
  double mass = 1.0;
  double strain_min = -1, strain_max = -1;  // < 0: no bound; frames of unknown strain always count
  std::string source;                  // the command line, written to the file's `source`
  bool quiet = false;                  // no "removed mean flow" line per LAMMPS frame on stderr
  double band_edges[2] = {kDefaultBandEdges[0], kDefaultBandEdges[1]};  // k d_m (anisotropy.hpp)
  // "velocity": E(k) of the nonaffine velocities; "density": the static structure factor
  // S(k) = |sum_i exp(-i k.r_i)|^2 / N of the positions on the same Lees-Edwards lattice, through the
  // same stage (unit weights and the mass 2 / L^2 make /map/E equal S(k); docs/spectrum.md)
  std::string field = "velocity";
};

struct FilesResult {
  int used = 0, skipped = 0;  // frames sampled, frames outside the strain window
  int n = 0, grid = 0;        // particles and grid of the first sampled frame
  double L = 0;
  std::optional<SpectrumStatistics> statistics;  // what was written
};

// Samples the frames and writes request.out. Throws std::invalid_argument on a bad grid, frames of
// another N or L than the first, or no frame in the strain window.
FilesResult spectrum_from_files(const FilesRequest& request);

// The table `sheardem spectrum` prints: samples, temperature, anisotropy with its errors, E(k) and
// A_j per shell, the file written.
void print_spectrum_report(std::FILE* out, const FilesRequest& request, const FilesResult& result);

}  // namespace sheardem::spectrum
