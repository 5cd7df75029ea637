// Host side of the spectrum stage (docs/spectrum.md): the Lees-Edwards mode layout, E(k) of one
// sample from the transform, the reductions (map, shells, axes, diagonals, angular harmonics)
// with their standard errors over samples, and the HDF5 output. No Kokkos.
#pragma once
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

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

// Running mean and standard error of a vector of quantities over samples.
struct RunningStats {
  std::vector<double> sum, sum2;
  std::int64_t n = 0;
  void add(const std::vector<double>& x);
  std::vector<double> mean() const;
  std::vector<double> standard_error() const;  // sqrt(var / n), var with n - 1; 0 for n < 2
};

struct SpectrumMeta {
  std::string method = "fast";
  double tolerance = 0;
  int kernel_width = 0;
  double oversampling = 0, beta = 0, error_bound = 0;
  int fine_nx = 0, fine_ny = 0;
  double strain_min = 0, strain_max = 0;
  std::string source;  // deck text or command line
};

// Accumulates samples of one (N, L, grid) and writes docs/spectrum.md's layout.
class SpectrumStatistics {
 public:
  static constexpr int kHarmonics = 9;  // q = 0 .. 8
  SpectrumStatistics(int grid, double L, double mass, int n_particles);
  // One sample: E on the lab grid (energy_map), its metadata, the measured error of the fast
  // path (< 0: not measured) and the temperature T = m <|c|^2> / 2 per particle.
  void add(const std::vector<double>& E, const ModeLayout& layout, double strain, double offset,
           double temperature, double error_estimate);
  std::int64_t samples() const { return map_.n; }
  std::vector<double> mean_map() const { return map_.mean(); }
  std::vector<double> map_standard_error() const { return map_.standard_error(); }
  std::vector<double> shell_mean() const { return shells_.mean(); }
  std::vector<double> anisotropy_mean() const { return aniso_.mean(); }  // per shell, 2<E cos4t>/<E>
  double max_error_estimate() const { return max_error_; }
  // 2 <E cos 4 theta> / <E> over all shells: mean and standard error over samples
  double anisotropy_index() const { return global_aniso_.mean().at(0); }
  double anisotropy_index_se() const { return global_aniso_.standard_error().at(0); }
  double mean_temperature() const {
    double t = 0;
    for (double x : temperature_) t += x;
    return temperature_.empty() ? 0.0 : t / double(temperature_.size());
  }
  int shells() const { return n_shells_; }
  void write(const std::string& path, const SpectrumMeta& meta) const;

 private:
  int grid_, K_, n_shells_;
  double L_, mass_;
  int n_;
  std::vector<int> shell_of_;          // per bin; 0: not in a shell
  std::vector<double> theta_;          // per bin
  std::vector<double> shell_count_;
  RunningStats map_, shells_, harm_cos_, harm_sin_, aniso_, axes_, global_aniso_, ky_shift_;
  std::vector<double> strain_, offset_, temperature_, error_;
  double max_error_ = -1;
};

}  // namespace sheardem::spectrum
