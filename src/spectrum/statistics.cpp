// The spectrum stage's statistics (statistics.hpp): mode layout, E of one sample, reductions, the summary
// with block-jackknife errors, checkpoints. The HDF5 layout is statistics_write.cpp.
#include "spectrum/statistics.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>


namespace sheardem::spectrum {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
int round_half_away(double a) { return int(a >= 0 ? std::floor(a + 0.5) : -std::floor(-a + 0.5)); }
}  // namespace

ModeLayout mode_layout(int grid, double offset, double L) {
  if (grid < 2 || grid % 2) throw std::invalid_argument("spectrum: the grid must be even and >= 2");
  ModeLayout m;
  m.grid = grid;
  m.K = grid / 2;
  double s = std::fmod(offset / L, 1.0);
  if (s < 0) s += 1.0;
  if (s >= 0.5) s -= 1.0;
  m.shear = s;
  m.shift.resize(2 * m.K + 1);
  for (int a = -m.K; a <= m.K; ++a) m.shift[a + m.K] = round_half_away(a * s);
  return m;
}

std::vector<double> energy_map(const ModeLayout& l, const std::vector<std::complex<double>>& F,
                               double mass, int n_particles, double L) {
  if (int(F.size()) != l.modes()) throw std::invalid_argument("spectrum: F has the wrong size");
  const double pre = mass * L * L / (2.0 * n_particles);
  std::vector<double> E(std::size_t(l.grid) * l.grid);
  for (int a = -l.K; a < l.K; ++a)
    for (int b = -l.K; b < l.K; ++b)
      E[std::size_t(a + l.K) * l.grid + (b + l.K)] =
          pre * 0.5 * (std::norm(F[l.index(a, b)]) + std::norm(F[l.index(-a, -b)]));
  return E;
}

SpectrumStatistics::SpectrumStatistics(int grid, double L, double mass, int n_particles)
    : grid_(grid), K_(grid / 2), n_shells_(grid / 2 - 1), L_(L), mass_(mass), n_(n_particles),
      blocks_(std::size_t(grid) * grid, kBlocks) {
  if (grid < 4 || grid % 2) throw std::invalid_argument("spectrum: the grid must be even and >= 4");
  shell_of_.assign(std::size_t(grid) * grid, 0);
  theta_.assign(shell_of_.size(), 0.0);
  shell_count_.assign(n_shells_ + 1, 0.0);
  for (int a = -K_; a < K_; ++a)
    for (int b = -K_; b < K_; ++b) {
      const std::size_t i = std::size_t(a + K_) * grid + (b + K_);
      const int j = round_half_away(std::sqrt(double(a * a + b * b)));  // j - 1/2 <= |n| < j + 1/2
      theta_[i] = std::atan2(double(b), double(a));
      if (j >= 1 && j <= n_shells_) {
        shell_of_[i] = j;
        shell_count_[j] += 1;
      }
    }
}

void SpectrumStatistics::add(const std::vector<double>& E, const ModeLayout& layout, double strain,
                             double offset, double temperature, double error_estimate) {
  if (E.size() != shell_of_.size()) throw std::invalid_argument("spectrum: map of the wrong size");
  std::vector<double> ky(grid_);
  for (int a = -K_; a < K_; ++a) ky[a + K_] = layout.shift[a + layout.K] - a * layout.shear;
  blocks_.add(E);
  ky_shift_.add(ky);
  strain_.push_back(strain);
  offset_.push_back(offset);
  temperature_.push_back(temperature);
  error_.push_back(error_estimate);
  if (error_estimate > max_error_) max_error_ = error_estimate;
}

std::vector<double> SpectrumStatistics::mean_map() const {
  std::vector<double> m(blocks_.size(), 0.0);
  const double n = double(samples());
  if (n == 0) return m;
  for (int b = 0; b < blocks_.blocks(); ++b)
    for (std::size_t i = 0; i < m.size(); ++i) m[i] += blocks_.sum(b)[i];
  for (double& v : m) v /= n;
  return m;
}

std::vector<double> SpectrumStatistics::shell_mean() const {
  const auto r = reduce(mean_map());
  return std::vector<double>(r.begin(), r.begin() + n_shells_);
}

// [shells S][harmonic_cos S x H][harmonic_sin S x H][axes 4 x (K - 1)]
std::vector<double> SpectrumStatistics::reduce(const std::vector<double>& E) const {
  const int S = n_shells_, H = kHarmonics, na = K_ - 1;
  std::vector<double> r(std::size_t(S) * (1 + 2 * H) + 4 * std::size_t(na), 0.0);
  double* shell = r.data();
  double* hc = shell + S;
  double* hs = hc + std::size_t(S) * H;
  double* axes = hs + std::size_t(S) * H;
  for (std::size_t i = 0; i < E.size(); ++i) {
    const int j = shell_of_[i];
    if (j == 0) continue;
    shell[j - 1] += E[i];
    for (int q = 0; q < H; ++q) {
      hc[std::size_t(j - 1) * H + q] += E[i] * std::cos(q * theta_[i]);
      hs[std::size_t(j - 1) * H + q] += E[i] * std::sin(q * theta_[i]);
    }
  }
  for (int j = 0; j < S; ++j) {
    const double c = shell_count_[j + 1];
    shell[j] /= c;
    for (int q = 0; q < H; ++q) {
      hc[std::size_t(j) * H + q] /= c;
      hs[std::size_t(j) * H + q] /= c;
    }
  }
  auto at = [&](int a, int b) { return E[std::size_t(a + K_) * grid_ + (b + K_)]; };
  for (int n = 1; n <= na; ++n) {
    axes[n - 1] = 0.5 * (at(n, 0) + at(-n, 0));
    axes[na + n - 1] = 0.5 * (at(0, n) + at(0, -n));
    axes[2 * na + n - 1] = 0.5 * (at(n, n) + at(-n, -n));
    axes[3 * na + n - 1] = 0.5 * (at(n, -n) + at(-n, n));
  }
  return r;
}


namespace {

// Legacy ratio 2<E cos4t>/<E> per shell and over all shells, from the reductions (reduce()).
double legacy_ratio(const std::vector<double>& red, int S, int H, const std::vector<double>& shell_count,
                    std::vector<double>& per_shell) {
  const double* hc = red.data() + S;
  per_shell.assign(S, 0.0);
  double num = 0, den = 0;
  for (int j = 0; j < S; ++j) {
    const double h0 = hc[std::size_t(j) * H], h4 = hc[std::size_t(j) * H + 4], c = shell_count[j + 1];
    per_shell[j] = h0 > 0 ? 2.0 * h4 / h0 : 0.0;
    num += h4 * c;
    den += h0 * c;
  }
  return den > 0 ? 2.0 * num / den : 0.0;
}

// tau_int of the linearised index over the full fine blocks, in samples.
double index_tau_int(const BlockSums& blocks, const AnisotropyFit& fit, const LatticeMap& bins,
                     const std::vector<double>& map) {
  std::vector<double> x;
  for (int b = 0; b < blocks.blocks(); ++b) {
    if (blocks.count(b) != blocks.block_length()) continue;
    double v = 0;
    const double inv = 1.0 / double(blocks.count(b));
    for (std::size_t i = 0; i < bins.bins.size(); ++i) {
      const std::size_t k = bins.bins[i].index;
      v += fit.gradient_j3[i] * (blocks.sum(b)[k] * inv / map[k] - 1.0);
    }
    x.push_back(v);
  }
  return std::max(0.5, integrated_autocorrelation_time(x) * double(blocks.block_length()));
}

// n_eff = n / (2 tau_int); jackknife groups of >= 5 tau_int samples where n allows, clamped to
// [min_groups, max_groups] and to the blocks there are.
ErrorSummary error_plan(std::int64_t n, double tau_int, int blocks, int min_groups, int max_groups) {
  ErrorSummary err;
  err.tau_int = tau_int;
  err.n_effective = double(n) / (2.0 * err.tau_int);
  const double target = std::ceil(5.0 * err.tau_int);
  int groups = int(std::floor(double(n) / target));
  err.long_enough = groups >= min_groups;
  groups = std::min({std::max(groups, min_groups), max_groups, blocks});
  err.groups = groups;
  err.block_length = groups > 0 ? double(n) / groups : 0.0;
  return err;
}

std::vector<double> part(const std::vector<double>& v, std::size_t off, std::size_t len) {
  return std::vector<double>(v.begin() + std::ptrdiff_t(off), v.begin() + std::ptrdiff_t(off + len));
}

// The fit's values with their errors: each quoted error the larger of the fit's and the
// jackknife's (jse from `off`: A_j, then index_j1, index_j3, the bands, k_half); the knot
// systematic, the cross-check.
void fill_fit(AnisotropySummary& an, const AnisotropyFit& fit, const LatticeMap& bins, const std::vector<double>& jse,
              std::size_t off, const std::vector<Band>& bands, double dk) {
  const int J = fit.shells;
  an.shells = J;
  an.A = fit.A;
  an.A_se_fit = fit.A_se;
  an.A_se_jackknife = part(jse, off, J);
  an.A_se.resize(J);
  for (int j = 0; j < J; ++j) an.A_se[j] = std::max(an.A_se_fit[j], an.A_se_jackknife[j]);
  off += J;
  an.index_j1_se_fit = fit.index_j1.se;
  an.index_j1_se_jackknife = jse[off];
  an.index_j1 = {fit.index_j1.A, std::max(fit.index_j1.se, jse[off])};
  an.index_j3_se_fit = fit.index_j3.se;
  an.index_j3_se_jackknife = jse[off + 1];
  an.index_j3 = {fit.index_j3.A, std::max(fit.index_j3.se, jse[off + 1])};
  an.n_bins = fit.n_bins;
  an.iterations = fit.iterations;
  an.converged = fit.converged;
  const KnotSystematic ks = knot_systematic(bins, fit.index_j3.A);
  an.index_j3_h07 = ks.index_h07;
  an.index_j3_h14 = ks.index_h14;
  an.systematic = ks.systematic;
  an.cross_check = equal_radius_index(bins, 5);
  off += 2;
  an.bands.clear();
  for (const Band& b : bands) {
    AnisotropySummary::BandResult r;
    r.band = b;
    const Index i = band_index(fit, b);
    r.se_fit = i.se;
    r.se_jackknife = jse[off++];
    r.index = {i.A, std::isfinite(i.A) ? std::max(i.se, r.se_jackknife) : kNaN};
    r.systematic = b.empty() ? kNaN : ks.of(fit, [&](const AnisotropyFit& f) { return band_index(f, b).A; });
    an.bands.push_back(r);
  }
  const Band& large = bands[1];
  an.k_half = {anisotropy_half_k(fit, large, dk), jse[off]};
  an.k_half_systematic = ks.of(fit, [&](const AnisotropyFit& f) { return anisotropy_half_k(f, large, dk); });
}

void fill_failed_fit(AnisotropySummary& an, const std::vector<Band>& bands) {
  an.shells = 0;
  an.bands.clear();
  for (const Band& b : bands) an.bands.push_back({b, {kNaN, kNaN}, kNaN, kNaN, kNaN});
  an.k_half = {kNaN, kNaN};
  an.k_half_systematic = kNaN;
  an.index_j1 = an.index_j3 = an.cross_check = {kNaN, kNaN};
  an.index_j3_h07 = an.index_j3_h14 = an.systematic = kNaN;
  an.index_j1_se_fit = an.index_j1_se_jackknife = an.index_j3_se_fit = an.index_j3_se_jackknife = kNaN;
}

}  // namespace

// Every estimate of a map as one vector [map, reductions, legacy per shell, legacy, fit A_j,
// index_j1, index_j3]: of the mean map (central) and of each delete-one-group mean (jackknife).
SpectrumSummary SpectrumStatistics::summary() const {
  SpectrumSummary out;
  const std::int64_t n = samples();
  const int S = n_shells_, H = kHarmonics, na = K_ - 1;
  out.map = mean_map();
  out.ky_shift_mean = ky_shift_.mean();
  if (out.ky_shift_mean.empty()) out.ky_shift_mean.assign(grid_, 0.0);
  const auto& shift = out.ky_shift_mean;

  const double dk = 2.0 * kPi / L_;
  const std::vector<Band> bands = this->bands();
  bool fit_ok = true;
  std::string fit_error;
  auto estimates = [&](const std::vector<double>& m, AnisotropyFit* keep, LatticeMap* keep_bins) {
    const std::vector<double> red = reduce(m);
    std::vector<double> leg;
    const double legacy = legacy_ratio(red, S, H, shell_count_, leg);
    std::vector<double> v = m;
    v.insert(v.end(), red.begin(), red.end());
    v.insert(v.end(), leg.begin(), leg.end());
    v.push_back(legacy);
    if (fit_ok) {
      try {
        LatticeMap lm = half_plane_bins(m, grid_, shift);
        AnisotropyFit f = fit_anisotropy(lm);
        v.insert(v.end(), f.A.begin(), f.A.end());
        v.push_back(f.index_j1.A);
        v.push_back(f.index_j3.A);
        for (const Band& b : bands) v.push_back(band_index(f, b).A);
        v.push_back(anisotropy_half_k(f, bands[1], dk));
        if (keep) *keep = std::move(f);
        if (keep_bins) *keep_bins = std::move(lm);
      } catch (const std::invalid_argument& e) {
        fit_ok = false;
        fit_error = e.what();
      }
    }
    return v;
  };
  AnisotropyFit fit;
  LatticeMap bins;
  const std::vector<double> central = estimates(out.map, &fit, &bins);
  const std::size_t G2 = out.map.size();
  const std::size_t red_size = std::size_t(S) * (1 + 2 * H) + 4 * std::size_t(na);

  // jackknife groups of >= 5 tau_int samples where the samples allow
  const double tau_int =
      fit_ok && fit.shells >= 3 && blocks_.blocks() >= 4 ? index_tau_int(blocks_, fit, bins, out.map) : 0.5;
  out.errors = error_plan(n, tau_int, blocks_.blocks(), kMinGroups, kMaxGroups);
  const int groups = out.errors.groups;
  std::vector<double> jse(central.size(), 0.0);
  if (groups >= 2) {
    const auto g = group_blocks(blocks_, groups);
    jse = jackknife_se(blocks_, g, groups, [&](const std::vector<double>& m) {
      auto v = estimates(m, nullptr, nullptr);
      v.resize(central.size(), kNaN);  // a failed refit leaves NaN, never a short vector
      return v;
    });
  }
  out.map_se = part(jse, 0, G2);
  std::size_t off = G2;
  for (auto [value, se, len] : {std::tuple{&out.shells, &out.shells_se, std::size_t(S)},
                                std::tuple{&out.harm_cos, &out.harm_cos_se, std::size_t(S) * H},
                                std::tuple{&out.harm_sin, &out.harm_sin_se, std::size_t(S) * H},
                                std::tuple{&out.axes, &out.axes_se, 4 * std::size_t(na)}}) {
    *value = part(central, off, len);
    *se = part(jse, off, len);
    off += len;
  }
  off = G2 + red_size;
  AnisotropySummary& an = out.anisotropy;
  an.legacy_shell = part(central, off, S);
  an.legacy_shell_se = part(jse, off, S);
  off += S;
  an.legacy = {central[off], jse[off]};
  off += 1;
  if (fit_ok) fill_fit(an, fit, bins, jse, off, bands, dk);
  else fill_failed_fit(an, bands);
  return out;
}

void SpectrumStatistics::set_band_edges(double e0, double e1) {
  static_cast<void>(standard_bands(e0, e1, 1.0, 1));  // throws on bad edges
  band_edges_[0] = e0;
  band_edges_[1] = e1;
}

std::vector<Band> SpectrumStatistics::bands() const {
  return standard_bands(band_edges_[0], band_edges_[1], 2.0 * kPi / L_, n_shells_);
}

std::map<std::string, std::vector<double>> SpectrumStatistics::state() const {
  std::map<std::string, std::vector<double>> s;
  s["shape"] = {double(grid_), L_, mass_, double(n_)};
  s["blocks"] = blocks_.state();
  s["ky_shift_sum"] = ky_shift_.sum;
  s["ky_shift_sum2"] = ky_shift_.sum2;
  s["ky_shift_n"] = {double(ky_shift_.n)};
  s["strain"] = strain_;
  s["le_offset"] = offset_;
  s["temperature"] = temperature_;
  s["error_estimate"] = error_;
  s["max_error"] = {max_error_};
  return s;
}

void SpectrumStatistics::restore(const std::map<std::string, std::vector<double>>& s) {
  auto get = [&](const char* name) -> const std::vector<double>& {
    const auto it = s.find(name);
    if (it == s.end()) throw std::invalid_argument(std::string("spectrum state: no '") + name + "'");
    return it->second;
  };
  const auto& shape = get("shape");
  if (shape.size() != 4 || int(shape[0]) != grid_ || shape[1] != L_ || shape[2] != mass_ || int(shape[3]) != n_)
    throw std::invalid_argument("spectrum state: of another grid, box, mass or N than this run's spectrum");
  BlockSums b(shell_of_.size(), kBlocks);
  b.restore(get("blocks"));
  if (b.size() != shell_of_.size()) throw std::invalid_argument("spectrum state: block maps of the wrong size");
  blocks_ = std::move(b);
  ky_shift_.sum = get("ky_shift_sum");
  ky_shift_.sum2 = get("ky_shift_sum2");
  ky_shift_.n = std::int64_t(get("ky_shift_n").at(0));
  strain_ = get("strain");
  offset_ = get("le_offset");
  temperature_ = get("temperature");
  error_ = get("error_estimate");
  max_error_ = get("max_error").at(0);
  if (strain_.size() != std::size_t(blocks_.samples()))
    throw std::invalid_argument("spectrum state: sample list and block maps disagree");
}

}  // namespace sheardem::spectrum
