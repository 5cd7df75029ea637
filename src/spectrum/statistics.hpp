// Host side of the spectrum stage (docs/spectrum.md): the Lees-Edwards mode layout, E(k) of one
// sample from the transform, the reductions (map, shells, axes, diagonals, angular harmonics),
// the anisotropy, their errors under time correlation, and the HDF5 output. No Kokkos.
#pragma once
#include <complex>
#include <cstdint>
#include <string>
#include <map>
#include <vector>

#include "spectrum/anisotropy.hpp"
#include "core/stats.hpp"

namespace sheardem::spectrum {

// The lab-frame k grid: bins (a, b), a, b = -K .. K-1 with K = grid / 2, at
// k = (2 pi / L) (a, b). A sample with LE offset s has the modes
//   k = (2 pi / L) (n_x, n_y - n_x shear),  shear = s~ / L, s~ = s mapped into [-L/2, L/2),
// (n_x, n_y) integers; bin (a, b) takes the mode n_x = a, n_y = b + shift(a) with
// shift(a) = round(a shear) (half away from zero), whose k_y lies within pi / L of the bin's.
// The transforms compute F on the (2K+1)^2 modes a, b = -K .. K (the + K edge gives E(-k)).
struct ModeLayout {
  int grid = 0, K = 0;
  double shear = 0;        // s~ / L in [-1/2, 1/2)
  std::vector<int> shift;  // shift(a), index a + K
  int modes() const { return (2 * K + 1) * (2 * K + 1); }
  int index(int a, int b) const { return (a + K) * (2 * K + 1) + (b + K); }
  int max_shift() const { return (K + 1) / 2 + 1; }  // bound on |shift(a)| for any offset
};
ModeLayout mode_layout(int grid, double offset, double L);

// E(a, b) = (m L^2 / 2N) (|F(a,b)|^2 + |F(-a,-b)|^2) / 2, grid x grid row-major (a major),
// from F = sum_i (vx + i vy) exp(-i k.r) on layout's modes: equals (m n0 / 2) |du(k)|^2.
std::vector<double> energy_map(const ModeLayout& layout, const std::vector<std::complex<double>>& F,
                               double mass, int n_particles, double L);

struct SpectrumMeta {
  std::string method = "fast";
  double tolerance = 0;
  int kernel_width = 0;
  double oversampling = 0, beta = 0, error_bound = 0;
  int fine_nx = 0, fine_ny = 0;
  double strain_min = 0, strain_max = 0;
  std::string source;  // deck text or command line
  std::string field = "velocity";  // "velocity": E(k); "density": S(k) (from_files.hpp)
};

// The anisotropy of the mean map (anisotropy.hpp) with its errors: the fit's own, the block
// jackknife's, the quoted larger one; the knot-spacing systematic; the model-free cross-check;
// the legacy ratio 2<E cos4t>/<E> (biased on the lattice, kept for comparison only).
struct AnisotropySummary {
  int shells = 0;
  std::vector<double> A, A_se, A_se_fit, A_se_jackknife;  // per shell j = 1..J
  Index index_j1, index_j3;                               // se quoted
  double index_j1_se_fit = 0, index_j1_se_jackknife = 0, index_j3_se_fit = 0, index_j3_se_jackknife = 0;
  double index_j3_h07 = 0, index_j3_h14 = 0, systematic = 0;
  Index cross_check;
  Index legacy;
  std::vector<double> legacy_shell, legacy_shell_se;
  int n_bins = 0, iterations = 0;
  bool converged = false;
  double knot_spacing = 1.0;
  // The band indices (anisotropy.hpp: box, large, meso, grain), each with the fit's and the
  // jackknife's se (quoted: the larger) and its knot systematic; the anisotropy length k_half.
  struct BandResult {
    Band band;
    Index index;  // se quoted
    double se_fit = 0, se_jackknife = 0, systematic = 0;
  };
  std::vector<BandResult> bands;
  Index k_half;  // se: the jackknife's
  double k_half_systematic = 0;
  const BandResult* band(const std::string& name) const {
    for (const auto& b : bands)
      if (b.band.name == name) return &b;
    return nullptr;
  }
};

// How the errors were made: tau_int of the index (samples), n_eff = n / (2 tau_int), the jackknife
// groups and their length, whether that length is >= 5 tau_int.
struct ErrorSummary {
  double tau_int = 0.5, n_effective = 0, block_length = 0;
  int groups = 0;
  bool long_enough = false;
};

// Everything write() puts in the file, computed from the accumulated blocks.
struct SpectrumSummary {
  std::vector<double> map, map_se;
  std::vector<double> shells, shells_se, harm_cos, harm_cos_se, harm_sin, harm_sin_se, axes, axes_se;
  std::vector<double> ky_shift_mean;
  AnisotropySummary anisotropy;
  ErrorSummary errors;
};

// Accumulates samples of one (N, L, grid) and writes docs/spectrum.md's layout. Samples are kept
// as at most kBlocks consecutive block sums of their maps (core/stats.hpp), from which every mean and
// every standard error (block jackknife: time correlation included) is made at the end.
class SpectrumStatistics {
 public:
  static constexpr int kHarmonics = 9;  // q = 0 .. 8
  static constexpr int kBlocks = 64;    // fine blocks kept (memory: kBlocks grid^2 doubles)
  static constexpr int kMinGroups = 10, kMaxGroups = 32;  // jackknife groups
  SpectrumStatistics(int grid, double L, double mass, int n_particles);
  // The band edges e0 < e1 in k d_m (anisotropy.hpp standard_bands; default 0.5, 1.5).
  void set_band_edges(double e0, double e1);
  std::vector<Band> bands() const;
  // One sample: E on the lab grid (energy_map), its metadata, the measured error of the fast
  // path (< 0: not measured) and the temperature T = m <|c|^2> / 2 per particle.
  void add(const std::vector<double>& E, const ModeLayout& layout, double strain, double offset,
           double temperature, double error_estimate);
  std::int64_t samples() const { return blocks_.samples(); }
  std::vector<double> mean_map() const;
  std::vector<double> map_standard_error() const { return summary().map_se; }  // block jackknife
  std::vector<double> shell_mean() const;
  double max_error_estimate() const { return max_error_; }
  double mean_temperature() const {
    double t = 0;
    for (double x : temperature_) t += x;
    return temperature_.empty() ? 0.0 : t / double(temperature_.size());
  }
  int shells() const { return n_shells_; }
  int grid() const { return grid_; }
  const BlockSums& blocks() const { return blocks_; }
  SpectrumSummary summary() const;
  void write(const std::string& path, const SpectrumMeta& meta) const;
  void write(const std::string& path, const SpectrumMeta& meta, const SpectrumSummary& s) const;

  // The accumulators as named double vectors (checkpoints: a resumed run continues bit for bit),
  // and back; restore() throws std::invalid_argument on a state of another grid or N.
  std::map<std::string, std::vector<double>> state() const;
  void restore(const std::map<std::string, std::vector<double>>& state);

 private:
  // The linear reductions of one map: shells, harmonics, axes (then legacy ratios from them).
  std::vector<double> reduce(const std::vector<double>& E) const;
  AnisotropySummary anisotropy_of(const std::vector<double>& map, const std::vector<double>& shift) const;

  int grid_, K_, n_shells_;
  double L_, mass_;
  double band_edges_[2] = {kDefaultBandEdges[0], kDefaultBandEdges[1]};
  int n_;
  std::vector<int> shell_of_;          // per bin; 0: not in a shell
  std::vector<double> theta_;          // per bin
  std::vector<double> shell_count_;
  BlockSums blocks_;
  RunningStats ky_shift_;
  std::vector<double> strain_, offset_, temperature_, error_;
  double max_error_ = -1;
};

}  // namespace sheardem::spectrum
