#include "spectrum/statistics.hpp"

#include <cmath>
#include <stdexcept>

#include "io/atomic_write.hpp"

namespace sheardem::spectrum {

namespace {
constexpr double kPiHost = 3.14159265358979323846;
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

void RunningStats::add(const std::vector<double>& x) {
  if (sum.empty()) {
    sum.assign(x.size(), 0.0);
    sum2.assign(x.size(), 0.0);
  }
  if (x.size() != sum.size()) throw std::invalid_argument("spectrum: sample of the wrong size");
  for (std::size_t i = 0; i < x.size(); ++i) {
    sum[i] += x[i];
    sum2[i] += x[i] * x[i];
  }
  ++n;
}

std::vector<double> RunningStats::mean() const {
  std::vector<double> m(sum.size(), 0.0);
  if (n > 0)
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = sum[i] / double(n);
  return m;
}

std::vector<double> RunningStats::standard_error() const {
  std::vector<double> e(sum.size(), 0.0);
  if (n < 2) return e;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double m = sum[i] / double(n);
    const double var = std::max(0.0, (sum2[i] - double(n) * m * m) / double(n - 1));
    e[i] = std::sqrt(var / double(n));
  }
  return e;
}

SpectrumStatistics::SpectrumStatistics(int grid, double L, double mass, int n_particles)
    : grid_(grid), K_(grid / 2), n_shells_(grid / 2 - 1), L_(L), mass_(mass), n_(n_particles) {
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
  const int S = n_shells_, H = kHarmonics;
  std::vector<double> shell(S, 0.0), hc(std::size_t(S) * H, 0.0), hs(std::size_t(S) * H, 0.0);
  for (std::size_t i = 0; i < E.size(); ++i) {
    const int j = shell_of_[i];
    if (j == 0) continue;
    shell[j - 1] += E[i];
    for (int q = 0; q < H; ++q) {
      hc[std::size_t(j - 1) * H + q] += E[i] * std::cos(q * theta_[i]);
      hs[std::size_t(j - 1) * H + q] += E[i] * std::sin(q * theta_[i]);
    }
  }
  std::vector<double> aniso(S, 0.0);
  double num = 0, den = 0;
  for (int j = 0; j < S; ++j) {
    const double c = shell_count_[j + 1];
    shell[j] /= c;
    for (int q = 0; q < H; ++q) {
      hc[std::size_t(j) * H + q] /= c;
      hs[std::size_t(j) * H + q] /= c;
    }
    const double h0 = hc[std::size_t(j) * H], h4 = hc[std::size_t(j) * H + 4];
    aniso[j] = h0 > 0 ? 2.0 * h4 / h0 : 0.0;
    num += h4 * c;
    den += h0 * c;
  }
  const int na = K_ - 1;
  std::vector<double> axes(std::size_t(4) * na);
  auto at = [&](int a, int b) { return E[std::size_t(a + K_) * grid_ + (b + K_)]; };
  for (int n = 1; n <= na; ++n) {
    axes[n - 1] = 0.5 * (at(n, 0) + at(-n, 0));
    axes[na + n - 1] = 0.5 * (at(0, n) + at(0, -n));
    axes[2 * na + n - 1] = 0.5 * (at(n, n) + at(-n, -n));
    axes[3 * na + n - 1] = 0.5 * (at(n, -n) + at(-n, n));
  }
  std::vector<double> ky(grid_);
  for (int a = -K_; a < K_; ++a) ky[a + K_] = layout.shift[a + layout.K] - a * layout.shear;
  map_.add(E);
  shells_.add(shell);
  harm_cos_.add(hc);
  harm_sin_.add(hs);
  aniso_.add(aniso);
  axes_.add(axes);
  global_aniso_.add({den > 0 ? 2.0 * num / den : 0.0});
  ky_shift_.add(ky);
  strain_.push_back(strain);
  offset_.push_back(offset);
  temperature_.push_back(temperature);
  error_.push_back(error_estimate);
  if (error_estimate > max_error_) max_error_ = error_estimate;
}

void SpectrumStatistics::write(const std::string& path, const SpectrumMeta& meta) const {
  if (map_.n == 0) throw std::runtime_error(path + ": no spectrum samples to write (strain window?)");
  const int G = grid_, S = n_shells_, na = K_ - 1;
  io::write_hdf5_atomically(path, [&](io::H5File& f) {
    f.write_attr("/", "format", "sheardem-spectrum");
    f.write_attr("/", "format_version", std::int64_t(1));
    f.write_attr("/", "n_particles", std::int64_t(n_));
    f.write_attr("/", "box_length", L_);
    f.write_attr("/", "mass", mass_);
    f.write_attr("/", "grid", std::int64_t(G));
    f.write_attr("/", "n_samples", std::int64_t(map_.n));
    f.write_attr("/", "method", meta.method);
    f.write_attr("/", "tolerance", meta.tolerance);
    f.write_attr("/", "kernel_width", std::int64_t(meta.kernel_width));
    f.write_attr("/", "kernel_beta", meta.beta);
    f.write_attr("/", "oversampling", meta.oversampling);
    f.write_attr("/", "fine_grid_nx", std::int64_t(meta.fine_nx));
    f.write_attr("/", "fine_grid_ny", std::int64_t(meta.fine_ny));
    f.write_attr("/", "error_bound", meta.error_bound);
    f.write_attr("/", "error_estimate", max_error_);
    f.write_attr("/", "strain_min", meta.strain_min);
    f.write_attr("/", "strain_max", meta.strain_max);
    f.write_attr("/", "source", meta.source);
    std::vector<double> k(G);
    std::vector<std::int64_t> idx(G);
    for (int a = -K_; a < K_; ++a) {
      k[a + K_] = 2.0 * kPiHost / L_ * a;
      idx[a + K_] = a;
    }
    f.write_1d("/grid/kx", k);
    f.write_1d("/grid/ky", k);
    f.write_1d("/grid/index", idx);
    f.write_1d("/grid/ky_shift_mean", ky_shift_.mean());
    f.write_2d("/map/E", map_.mean(), G, G);
    f.write_2d("/map/E_se", map_.standard_error(), G, G);
    std::vector<double> ks(S), cnt(S);
    for (int j = 1; j <= S; ++j) {
      ks[j - 1] = 2.0 * kPiHost / L_ * j;
      cnt[j - 1] = shell_count_[j];
    }
    f.write_1d("/shells/k", ks);
    f.write_1d("/shells/count", cnt);
    f.write_1d("/shells/E", shells_.mean());
    f.write_1d("/shells/E_se", shells_.standard_error());
    f.write_2d("/shells/harmonic_cos", harm_cos_.mean(), S, kHarmonics);
    f.write_2d("/shells/harmonic_cos_se", harm_cos_.standard_error(), S, kHarmonics);
    f.write_2d("/shells/harmonic_sin", harm_sin_.mean(), S, kHarmonics);
    f.write_2d("/shells/harmonic_sin_se", harm_sin_.standard_error(), S, kHarmonics);
    f.write_1d("/shells/anisotropy", aniso_.mean());
    f.write_1d("/shells/anisotropy_se", aniso_.standard_error());
    f.write_1d("/anisotropy_index", global_aniso_.mean());
    f.write_1d("/anisotropy_index_se", global_aniso_.standard_error());
    std::vector<double> kax(na), kdg(na);
    for (int n = 1; n <= na; ++n) {
      kax[n - 1] = 2.0 * kPiHost / L_ * n;
      kdg[n - 1] = std::sqrt(2.0) * kax[n - 1];
    }
    const auto am = axes_.mean(), ae = axes_.standard_error();
    auto part = [&](const std::vector<double>& v, int p) {
      return std::vector<double>(v.begin() + std::ptrdiff_t(p) * na, v.begin() + std::ptrdiff_t(p + 1) * na);
    };
    f.write_1d("/axes/k", kax);
    f.write_1d("/axes/E_kx", part(am, 0));
    f.write_1d("/axes/E_kx_se", part(ae, 0));
    f.write_1d("/axes/E_ky", part(am, 1));
    f.write_1d("/axes/E_ky_se", part(ae, 1));
    f.write_1d("/axes/k_diagonal", kdg);
    f.write_1d("/axes/E_diagonal", part(am, 2));
    f.write_1d("/axes/E_diagonal_se", part(ae, 2));
    f.write_1d("/axes/E_antidiagonal", part(am, 3));
    f.write_1d("/axes/E_antidiagonal_se", part(ae, 3));
    f.write_1d("/samples/strain", strain_);
    f.write_1d("/samples/le_offset", offset_);
    f.write_1d("/samples/temperature", temperature_);
    f.write_1d("/samples/error_estimate", error_);
  });
}

}  // namespace sheardem::spectrum
