// The anisotropy of a map E(k) on the square lattice k = (2 pi / L)(n_x, n_y), unbiased by the
// lattice (docs/spectrum.md, "Anisotropy"). Host only, no Kokkos.
//
// On the lattice a shell's axis bins and diagonal bins sit at different |n| (shell 1: 1 and
// sqrt 2), so any decaying isotropic E(|k|) gives 2 <E cos 4t> / <E> > 0 shell by shell. The
// estimator fits the radial dependence and the angular one jointly, over the half-plane bins:
//
//   ln E_i = sum_m g_m B_m(ln|n_i|) + ln(1 + A_j(i) cos 4 t_i),
//
// B_m clamped cubic B-splines on [0, ln(J + 1/2)] with knots spaced <= h in ln|n|, one A_j per
// shell j (bins with round-half-away(|n|) = j), unweighted least squares (the noise of ln E of a
// mean map is nearly the same in every bin), Gauss-Newton from the linear solution with step
// halving (1 + A c > 0.05, residual never grows). Covariance s^2 (J^T J)^-1, s^2 = |r|^2 / dof.
// The index over shells j >= j0 is A = sum w_j A_j, w_j ~ 1 / C_jj, se^2 = w^T C w.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace sheardem::spectrum {

// One bin of a map: where it sits on the lattice (in units of 2 pi / L; may be off-integer, e.g.
// the mean k_y of a Lees-Edwards column), its shell (from the nominal integer bin) and its E.
struct LatticeBin {
  double nx = 0, ny = 0;
  int shell = 0;
  int n2 = 0;  // nominal a^2 + b^2 (for the model-free cross-check)
  std::size_t index = 0;  // position in the map it came from
  double E = 0;
};

// The half-plane bins (a > 0, or a = 0 and b > 0) of shells 1..J of a map E[i][j] (row-major)
// whose rows have lattice index row_index[i] and columns col_index[j]; J is the largest shell
// that lies wholly inside the map. row_shift[i] (may be empty) is added to the bin's n_y (the
// Lees-Edwards mean shift of the column: SpectrumStatistics' ky_shift_mean).
struct LatticeMap {
  std::vector<LatticeBin> bins;
  int shells = 0;  // J
};
LatticeMap half_plane_bins(const std::vector<double>& E, const std::vector<int>& row_index,
                           const std::vector<int>& col_index, const std::vector<double>& row_shift = {});
// The spectrum stage's grid: a, b = -K .. K-1 on rows and columns, K = grid / 2.
LatticeMap half_plane_bins(const std::vector<double>& E, int grid, const std::vector<double>& row_shift = {});

// cos 4 theta of the lattice point (a, b) without trigonometry.
double cos4(double a, double b);

struct FitOptions {
  double knot_spacing = 1.0;  // h, in ln|n|
  int max_iterations = 200;
};

// The weighted index over a range of shells with its standard error.
struct Index {
  double A = 0, se = 0;
};

struct AnisotropyFit {
  int shells = 0;                   // J; A[j - 1] is shell j
  std::vector<double> A, A_se;      // per shell, se from the fit covariance
  std::vector<double> cov;          // J x J covariance of the A_j, s^2 (J^T J)^-1
  std::vector<double> cov_unit;     // (J^T J)^-1 of the A_j: the weights (also for a perfect fit)
  Index index_j1, index_j3;         // over shells >= 1 and >= 3
  int n_bins = 0, n_params = 0, iterations = 0;
  bool converged = false;
  double residual_s2 = 0;           // |r|^2 / dof
  // d index_j3 / d ln E_i at the solution, per bin (to linearise the index about the fit)
  std::vector<double> gradient_j3;
};

// Throws std::invalid_argument on a map with a non-positive or non-finite E in a fitted bin, or
// with too few bins for the parameters.
AnisotropyFit fit_anisotropy(const LatticeMap& map, const FitOptions& o = {});

// The index over shells >= first of a fit (weights 1 / C_jj).
Index weighted_index(const AnisotropyFit& f, int first);

// The index over the shells first..last (weights 1 / C_jj; NaN when the range holds no shell).
Index shell_range_index(const AnisotropyFit& f, int first, int last);

// Bands of wave number in units of 1 / d_m (docs/spectrum.md, "Bands"): a band holds the shells j
// (k_j = j dk) with k_min <= k_j < k_max, and its index is the inverse-variance mean of their A_j
// (weights 1 / C_jj, the same as the j >= 3 index). The project's bands, from two edges e0 < e1
// (deck key spectrum.band_edges, default 0.5 and 1.5):
//   box   shells 1 and 2 (k = dk, 2 dk: the box scale, whatever L),
//   large k d_m < e0   (the paper's cross, Fig. 2 (a); its verdict is the headline),
//   meso  e0 <= k d_m < e1,
//   grain k d_m >= e1  (to the last full shell).
struct Band {
  std::string name;
  double k_min = 0, k_max = 0;  // the range asked for, in 1 / d_m (box: dk and 2 dk)
  int first = 1, last = 0;      // its shells; last < first: the map holds none
  bool empty() const { return last < first; }
};
inline constexpr double kDefaultBandEdges[2] = {0.5, 1.5};
// Throws std::invalid_argument unless 0 < e0 < e1 (finite).
std::vector<Band> standard_bands(double e0, double e1, double dk, int shells);
Index band_index(const AnisotropyFit& f, const Band& b);

// The anisotropy length: the wave number k_half at which A(k) falls to half the large-band index,
// from A(k) smoothed over neighbouring shells (inverse-variance mean over |i - j| <= max(1, 0.3 j)):
// the last shell (from the large band's first on) whose smoothed A is at or above half, and k
// interpolated linearly between it and the next shell, below half. So A(k) stays below half beyond
// k_half, and noisy box shells (a negative shell 1) cannot put it at the box scale. NaN when the
// large-band index is not positive, or no shell is at half, or the last shell of the map still is.
double anisotropy_half_k(const AnisotropyFit& f, const Band& large, double dk);

// The knot-spacing systematic of the j >= 3 index: refits with h * 0.7 and h * 1.4, and the larger
// difference to `index` (the index at h). The two refits are kept (the bands' systematics).
struct KnotSystematic {
  double index_h07 = 0, index_h14 = 0, systematic = 0;
  AnisotropyFit fit_h07, fit_h14;
  // the larger difference of a quantity q(fit) between the refits and the fit at h
  template <class Q>
  double of(const AnisotropyFit& at_h, Q q) const;
};
KnotSystematic knot_systematic(const LatticeMap& map, double index, const FitOptions& o = {});

// Model-free cross-check: bins of equal nominal |n|^2 in shells >= first_shell, groups holding at
// least two different cos 4 theta: ln E_i = alpha_group + ln(1 + A cos 4 t_i), one A. NaN (and
// se NaN) when there is no such group.
Index equal_radius_index(const LatticeMap& map, int first_shell = 5);

template <class Q>
double KnotSystematic::of(const AnisotropyFit& at_h, Q q) const {
  const double a = q(at_h), b = q(fit_h07), c = q(fit_h14);
  return std::max(std::abs(b - a), std::abs(c - a));
}

}  // namespace sheardem::spectrum
