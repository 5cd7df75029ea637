// The HDF5 layout of the spectrum stage (docs/spectrum.md, format sheardem-spectrum 2), one group
// per function, written in the order the format lists them.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
#include "spectrum/statistics.hpp"

namespace sheardem::spectrum {

namespace {

// /grid: the lab k grid (2 pi / L) a, a = -K .. K-1, and the mean k_y shift; /map: E and its se.
void write_grid_and_map(io::H5File& f, const SpectrumSummary& s, int G, double L) {
  const int K = G / 2;
  std::vector<double> k(G);
  std::vector<std::int64_t> idx(G);
  for (int a = -K; a < K; ++a) {
    k[a + K] = 2.0 * kPi / L * a;
    idx[a + K] = a;
  }
  f.write_1d("/grid/kx", k);
  f.write_1d("/grid/ky", k);
  f.write_1d("/grid/index", idx);
  f.write_1d("/grid/ky_shift_mean", s.ky_shift_mean);
  f.write_2d("/map/E", s.map, G, G);
  f.write_2d("/map/E_se", s.map_se, G, G);
}

// /shells: E(k) and its harmonics per shell j = 1 .. S, the legacy ratio per shell.
void write_shells(io::H5File& f, const SpectrumSummary& s, const std::vector<double>& shell_count, int S,
                  double L) {
  const AnisotropySummary& an = s.anisotropy;
  std::vector<double> ks(S), cnt(S);
  for (int j = 1; j <= S; ++j) {
    ks[j - 1] = 2.0 * kPi / L * j;
    cnt[j - 1] = shell_count[j];
  }
  f.write_1d("/shells/k", ks);
  f.write_1d("/shells/count", cnt);
  f.write_1d("/shells/E", s.shells);
  f.write_1d("/shells/E_se", s.shells_se);
  f.write_2d("/shells/harmonic_cos", s.harm_cos, S, SpectrumStatistics::kHarmonics);
  f.write_2d("/shells/harmonic_cos_se", s.harm_cos_se, S, SpectrumStatistics::kHarmonics);
  f.write_2d("/shells/harmonic_sin", s.harm_sin, S, SpectrumStatistics::kHarmonics);
  f.write_2d("/shells/harmonic_sin_se", s.harm_sin_se, S, SpectrumStatistics::kHarmonics);
  f.write_1d("/shells/anisotropy_legacy", an.legacy_shell);
  f.write_1d("/shells/anisotropy_legacy_se", an.legacy_shell_se);
}

// /anisotropy_index (+ _se) and /anisotropy: the fit per shell, the indices with their errors.
void write_anisotropy(io::H5File& f, const AnisotropySummary& an, double L) {
  f.write_1d("/anisotropy_index", std::vector<double>{an.index_j3.A});
  f.write_1d("/anisotropy_index_se", std::vector<double>{an.index_j3.se});
  const int J = an.shells;
  std::vector<double> shell(J), kj(J);
  for (int j = 1; j <= J; ++j) {
    shell[j - 1] = j;
    kj[j - 1] = 2.0 * kPi / L * j;
  }
  f.write_1d("/anisotropy/shell", shell);
  f.write_1d("/anisotropy/k", kj);
  f.write_1d("/anisotropy/A", an.A);
  f.write_1d("/anisotropy/A_se", an.A_se);
  f.write_1d("/anisotropy/A_se_fit", an.A_se_fit);
  f.write_1d("/anisotropy/A_se_jackknife", an.A_se_jackknife);
  auto one = [&](const std::string& name, double v) { f.write_1d("/anisotropy/" + name, std::vector<double>{v}); };
  one("index_j1", an.index_j1.A);
  one("index_j1_se", an.index_j1.se);
  one("index_j1_se_fit", an.index_j1_se_fit);
  one("index_j1_se_jackknife", an.index_j1_se_jackknife);
  one("index_j3", an.index_j3.A);
  one("index_j3_se", an.index_j3.se);
  one("index_j3_se_fit", an.index_j3_se_fit);
  one("index_j3_se_jackknife", an.index_j3_se_jackknife);
  one("index_j3_h07", an.index_j3_h07);
  one("index_j3_h14", an.index_j3_h14);
  one("systematic", an.systematic);
  one("cross_check_index", an.cross_check.A);
  one("cross_check_index_se", an.cross_check.se);
  one("legacy_index", an.legacy.A);
  one("legacy_index_se", an.legacy.se);
  // /anisotropy/bands/<name>: A, A_se (quoted), A_se_fit, A_se_jackknife, systematic (scalars as
  // 1-element datasets, as the indices above); attributes k_min, k_max (1 / d_m), the shells.
  for (const auto& b : an.bands) {
    const std::string g = "/anisotropy/bands/" + b.band.name;
    f.write_1d(g + "/A", std::vector<double>{b.index.A});
    f.write_1d(g + "/A_se", std::vector<double>{b.index.se});
    f.write_1d(g + "/A_se_fit", std::vector<double>{b.se_fit});
    f.write_1d(g + "/A_se_jackknife", std::vector<double>{b.se_jackknife});
    f.write_1d(g + "/systematic", std::vector<double>{b.systematic});
    f.write_attr(g, "k_min", b.band.k_min);
    f.write_attr(g, "k_max", std::isfinite(b.band.k_max) ? b.band.k_max : 2.0 * kPi / L * J);
    f.write_attr(g, "shell_first", std::int64_t(b.band.first));
    f.write_attr(g, "shell_last", std::int64_t(b.band.last));
    f.write_attr(g, "shells", b.band.empty() ? std::string("none")
                                             : std::to_string(b.band.first) + "-" + std::to_string(b.band.last));
  }
  // /anisotropy/length: k_half, where A(k) falls to half the large-band index (anisotropy.hpp)
  f.write_1d("/anisotropy/length/k_half", std::vector<double>{an.k_half.A});
  f.write_1d("/anisotropy/length/k_half_se", std::vector<double>{an.k_half.se});
  f.write_1d("/anisotropy/length/k_half_systematic", std::vector<double>{an.k_half_systematic});
  f.write_attr("/anisotropy", "method", "spline-log-fit");
  f.write_attr("/anisotropy", "knot_spacing", an.knot_spacing);
  f.write_attr("/anisotropy", "n_bins", std::int64_t(an.n_bins));
  f.write_attr("/anisotropy", "iterations", std::int64_t(an.iterations));
  f.write_attr("/anisotropy", "converged", std::int64_t(an.converged ? 1 : 0));
}

// /errors: how the errors were made; /blocks: the fine block means of the map and their counts.
void write_errors_and_blocks(io::H5File& f, const ErrorSummary& e, const BlockSums& blocks, int G) {
  f.write_1d("/errors/tau_int", std::vector<double>{e.tau_int});
  f.write_1d("/errors/n_effective", std::vector<double>{e.n_effective});
  f.write_1d("/errors/n_blocks", std::vector<double>{double(e.groups)});
  f.write_1d("/errors/block_length", std::vector<double>{e.block_length});
  f.write_1d("/errors/blocks_long_enough", std::vector<double>{e.long_enough ? 1.0 : 0.0});
  std::vector<double> bmaps, bcount;
  for (int b = 0; b < blocks.blocks(); ++b) {
    const double inv = 1.0 / double(blocks.count(b));
    for (double v : blocks.sum(b)) bmaps.push_back(v * inv);
    bcount.push_back(double(blocks.count(b)));
  }
  f.write_2d("/blocks/E", bmaps, std::size_t(blocks.blocks()), std::size_t(G) * G);
  f.write_1d("/blocks/count", bcount);
}

// /axes: E along k_x, k_y and the two diagonals, n = 1 .. K - 1.
void write_axes(io::H5File& f, const SpectrumSummary& s, int na, double L) {
  std::vector<double> kax(na), kdg(na);
  for (int n = 1; n <= na; ++n) {
    kax[n - 1] = 2.0 * kPi / L * n;
    kdg[n - 1] = std::sqrt(2.0) * kax[n - 1];
  }
  auto part = [&](const std::vector<double>& v, int p) {
    return std::vector<double>(v.begin() + std::ptrdiff_t(p) * na, v.begin() + std::ptrdiff_t(p + 1) * na);
  };
  f.write_1d("/axes/k", kax);
  f.write_1d("/axes/E_kx", part(s.axes, 0));
  f.write_1d("/axes/E_kx_se", part(s.axes_se, 0));
  f.write_1d("/axes/E_ky", part(s.axes, 1));
  f.write_1d("/axes/E_ky_se", part(s.axes_se, 1));
  f.write_1d("/axes/k_diagonal", kdg);
  f.write_1d("/axes/E_diagonal", part(s.axes, 2));
  f.write_1d("/axes/E_diagonal_se", part(s.axes_se, 2));
  f.write_1d("/axes/E_antidiagonal", part(s.axes, 3));
  f.write_1d("/axes/E_antidiagonal_se", part(s.axes_se, 3));
}

}  // namespace

void SpectrumStatistics::write(const std::string& path, const SpectrumMeta& meta) const {
  write(path, meta, summary());
}

void SpectrumStatistics::write(const std::string& path, const SpectrumMeta& meta, const SpectrumSummary& s) const {
  if (samples() == 0) throw std::runtime_error(path + ": no spectrum samples to write (strain window?)");
  const int G = grid_;
  io::write_hdf5_atomically(path, [&](io::H5File& f) {
    io::write_format_attrs(f, "sheardem-spectrum", 2);
    f.write_attr("/", "n_particles", std::int64_t(n_));
    f.write_attr("/", "box_length", L_);
    f.write_attr("/", "mass", mass_);
    f.write_attr("/", "grid", std::int64_t(G));
    f.write_attr("/", "n_samples", std::int64_t(samples()));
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
    f.write_attr("/", "field", meta.field);
    write_grid_and_map(f, s, G, L_);
    write_shells(f, s, shell_count_, n_shells_, L_);
    write_anisotropy(f, s.anisotropy, L_);
    write_errors_and_blocks(f, s.errors, blocks_, G);
    write_axes(f, s, K_ - 1, L_);
    f.write_1d("/samples/strain", strain_);
    f.write_1d("/samples/le_offset", offset_);
    f.write_1d("/samples/temperature", temperature_);
    f.write_1d("/samples/error_estimate", error_);
  });
}

}  // namespace sheardem::spectrum
