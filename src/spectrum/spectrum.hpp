// The spectrum stage on the device (docs/spectrum.md): Transform<ExecSpace> computes
// F(k) = sum_i (vx_i + i vy_i) exp(-i k.r_i) on the Lees-Edwards-compatible modes of a sample,
// by the type-1 NUFFT (fast) or the direct sum (exact); SpectrumAccumulator<ExecSpace> turns
// samples into E(k) = (m n0 / 2) |du(k)|^2 and its reductions and writes them.
#pragma once
#include <fmt/format.h>

#include <complex>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "deck/deck.hpp"
#include "deck/params.hpp"
#include "kernels/direct_sum.hpp"
#include "kernels/spread.hpp"
#include "spectrum/nufft.hpp"
#include "spectrum/statistics.hpp"
#include "system/box.hpp"
#include "system/system.hpp"

namespace sheardem::spectrum {

enum class Method { fast, exact };

struct Options {
  int grid = 64;               // lab k-grid points per axis (even)
  Method method = Method::fast;
  double tolerance = 1e-6;     // fast path
  int check_modes = 16;        // fast path: modes re-done by the direct sum per sample (0: none)
  double band_edges[2] = {kDefaultBandEdges[0], kDefaultBandEdges[1]};  // k d_m (anisotropy.hpp)
};

template <class ExecSpace>
class Transform {
 public:
  using memory_space = typename ExecSpace::memory_space;
  using dview = Kokkos::View<double*, memory_space>;
  using iview = Kokkos::View<int*, memory_space>;
  // The FFT buffer is host memory (fftw_malloc): the spread kernel may write into it only when
  // ExecSpace can reach HostSpace. (Whether the host can reach memory_space is the wrong question:
  // under CUDA UVM it can, yet a CUDA kernel cannot write a host allocation.)
  static constexpr bool spread_into_fft_buffer =
      Kokkos::SpaceAccessibility<ExecSpace, Kokkos::HostSpace>::accessible;

  Transform(int n_particles, double L, const Options& o)
      : n_(n_particles), L_(L), opt_(o), kernel_(choose_kernel(o.tolerance)) {
    const ModeLayout l0 = mode_layout(o.grid, 0.0, L);
    K_ = l0.K;
    Ky_ = l0.K + l0.max_shift();
    u_ = dview("sheardem::Spectrum::u", n_);
    v_ = dview("sheardem::Spectrum::v", n_);
    const int n_modes = l0.modes();
    mx_ = iview("sheardem::Spectrum::mx", n_modes);
    my_ = iview("sheardem::Spectrum::my", n_modes);
    out_ = dview("sheardem::Spectrum::out", 2 * n_modes);
    if (o.method == Method::fast) {
      nfx_ = fft_friendly(kmax(int(std::ceil(kernel_.oversampling * (2 * K_ + 1))), 2 * kernel_.width));
      nfy_ = fft_friendly(kmax(int(std::ceil(kernel_.oversampling * (2 * Ky_ + 1))), 2 * kernel_.width));
      fft_ = std::make_unique<Fft2d>(nfx_, nfy_);
      const std::size_t cells = std::size_t(2) * nfx_ * nfy_;
      if constexpr (spread_into_fft_buffer) {
        grid_ = Kokkos::View<double*, memory_space>(fft_->data(), cells);  // unmanaged: spread into the FFT buffer
      } else {
        grid_ = dview("sheardem::Spectrum::grid", cells);
      }
      phx_ = kernel_fourier(kernel_, nfx_, K_);
      phy_ = kernel_fourier(kernel_, nfy_, Ky_);
    }
  }

  const EsKernel& kernel() const { return kernel_; }
  int fine_nx() const { return nfx_; }
  int fine_ny() const { return nfy_; }
  // Relative l2 error of the last fast transform on the check modes (< 0: not measured).
  double last_error_estimate() const { return last_error_; }

  // F on layout's (2K+1)^2 modes (layout from mode_layout(grid, offset, L)).
  template <class V>
  void compute(const V& x, const V& y, const V& vx, const V& vy, const ModeLayout& layout,
               std::vector<std::complex<double>>& F) {
    sheared_coordinates<ExecSpace>(x, y, n_, L_, layout.shear, u_, v_);
    F.assign(layout.modes(), {0.0, 0.0});
    if (opt_.method == Method::exact) {
      exact_modes(vx, vy, layout, F);
      last_error_ = -1;
      return;
    }
    fast_modes(vx, vy, layout, F);
    last_error_ = -1;
    if (opt_.check_modes > 0) check(vx, vy, layout, F);
  }

 private:
  template <class V>
  void exact_modes(const V& vx, const V& vy, const ModeLayout& l, std::vector<std::complex<double>>& F) {
    auto hx = Kokkos::create_mirror_view(mx_);
    auto hy = Kokkos::create_mirror_view(my_);
    for (int a = -l.K; a <= l.K; ++a)
      for (int b = -l.K; b <= l.K; ++b) {
        hx(l.index(a, b)) = a;
        hy(l.index(a, b)) = b + l.shift[a + l.K];
      }
    run_direct(vx, vy, hx, hy, l.modes(), F);
  }

  template <class V, class H>
  void run_direct(const V& vx, const V& vy, const H& hx, const H& hy, int count,
                  std::vector<std::complex<double>>& F) {
    Kokkos::deep_copy(mx_, hx);
    Kokkos::deep_copy(my_, hy);
    direct_sum<ExecSpace>(u_, v_, vx, vy, n_, mx_, my_, count, out_);
    auto ho = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out_);
    F.resize(count);
    for (int m = 0; m < count; ++m) F[m] = {ho(2 * m), ho(2 * m + 1)};
  }

  template <class V>
  void fast_modes(const V& vx, const V& vy, const ModeLayout& l, std::vector<std::complex<double>>& F) {
    Kokkos::deep_copy(grid_, 0.0);
    spread<ExecSpace>(u_, v_, vx, vy, n_, nfx_, nfy_, kernel_.width, kernel_.beta, grid_);
    Kokkos::fence();
    if constexpr (!spread_into_fft_buffer) {
      Kokkos::View<double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(
          fft_->data(), grid_.extent(0));
      Kokkos::deep_copy(h, grid_);
    }
    fft_->forward();
    const double* B = fft_->data();
    for (int a = -l.K; a <= l.K; ++a) {
      const int ix = a < 0 ? a + nfx_ : a;
      for (int b = -l.K; b <= l.K; ++b) {
        const int ny = b + l.shift[a + l.K];
        const int iy = ny < 0 ? ny + nfy_ : ny;
        const std::size_t c = 2 * (std::size_t(ix) * nfy_ + iy);
        const double d = 1.0 / (phx_[a + K_] * phy_[ny + Ky_]);
        F[l.index(a, b)] = {B[c] * d, B[c + 1] * d};
      }
    }
  }

  // Direct sum on check_modes modes spread over the grid: relative l2 error of the fast path.
  template <class V>
  void check(const V& vx, const V& vy, const ModeLayout& l, const std::vector<std::complex<double>>& F) {
    const int total = l.modes(), count = kmin(opt_.check_modes, total);
    auto hx = Kokkos::create_mirror_view(mx_);
    auto hy = Kokkos::create_mirror_view(my_);
    std::vector<int> which(count);
    const int side = 2 * l.K + 1;
    for (int m = 0; m < count; ++m) {
      const long idx = (long(m) * 7919 * 2 + 1) % total;  // a fixed, scattered subset
      which[m] = int(idx);
      const int a = int(idx / side) - l.K, b = int(idx % side) - l.K;
      hx(m) = a;
      hy(m) = b + l.shift[a + l.K];
    }
    std::vector<std::complex<double>> G;
    run_direct(vx, vy, hx, hy, count, G);
    double num = 0, den = 0;
    for (int m = 0; m < count; ++m) {
      num += std::norm(F[which[m]] - G[m]);
      den += std::norm(G[m]);
    }
    last_error_ = den > 0 ? std::sqrt(num / den) : 0.0;
  }

  int n_;
  double L_;
  Options opt_;
  EsKernel kernel_;
  int K_ = 0, Ky_ = 0, nfx_ = 0, nfy_ = 0;
  dview u_, v_, out_, grid_;
  iview mx_, my_;
  std::unique_ptr<Fft2d> fft_;
  std::vector<double> phx_, phy_;
  double last_error_ = -1;
};

// Sum of vx^2 + vy^2 (for the temperature of a sample).
template <class ExecSpace, class V>
double sum_squares(const V& vx, const V& vy, int n) {
  double s = 0;
  Kokkos::parallel_reduce(
      "sheardem::Spectrum::sum_squares", Kokkos::RangePolicy<ExecSpace>(0, n),
      KOKKOS_LAMBDA(const int i, double& acc) { acc += vx(i) * vx(i) + vy(i) * vy(i); }, s);
  return s;
}

// In-situ and offline accumulation: sample() per configuration, write() at the end.
template <class ExecSpace>
class SpectrumAccumulator {
 public:
  SpectrumAccumulator(int n_particles, double L, double mass, const Options& o)
      : n_(n_particles), L_(L), mass_(mass), opt_(o), transform_(n_particles, L, o),
        stats_(o.grid, L, mass, n_particles) {
    stats_.set_band_edges(o.band_edges[0], o.band_edges[1]);
  }

  // Views of positions in [0, L)^2 (or any LE image) and nonaffine velocities.
  template <class V>
  void sample(const V& x, const V& y, const V& vx, const V& vy, double offset, double strain) {
    const ModeLayout l = mode_layout(opt_.grid, offset, L_);
    transform_.compute(x, y, vx, vy, l, F_);
    const std::vector<double> E = energy_map(l, F_, mass_, n_, L_);
    const double T = 0.5 * mass_ * sum_squares<ExecSpace>(vx, vy, n_) / n_;
    stats_.add(E, l, strain, offset, T, transform_.last_error_estimate());
  }
  void sample(const System<ExecSpace>& s, const Box& box, double strain) {
    sample(s.x, s.y, s.vx, s.vy, box.offset, strain);
  }

  const SpectrumStatistics& statistics() const { return stats_; }
  // Continue from SpectrumStatistics::state() (a checkpoint): throws std::invalid_argument when
  // it is of another grid, box, mass or N.
  void restore(const std::map<std::string, std::vector<double>>& state) { stats_.restore(state); }
  const Transform<ExecSpace>& transform() const { return transform_; }
  std::int64_t samples() const { return stats_.samples(); }

  void write(const std::string& path, double strain_min, double strain_max,
             const std::string& source, const std::string& field = "velocity") const {
    SpectrumMeta m;
    m.field = field;
    m.method = opt_.method == Method::fast ? "fast" : "exact";
    m.tolerance = opt_.method == Method::fast ? opt_.tolerance : 0.0;
    const EsKernel& k = transform_.kernel();
    if (opt_.method == Method::fast) {
      m.kernel_width = k.width;
      m.oversampling = k.oversampling;
      m.beta = k.beta;
      m.error_bound = k.error_bound;
      m.fine_nx = transform_.fine_nx();
      m.fine_ny = transform_.fine_ny();
    }
    m.strain_min = strain_min;
    m.strain_max = strain_max;
    m.source = source;
    stats_.write(path, m);
  }

 private:
  int n_;
  double L_, mass_;
  Options opt_;
  Transform<ExecSpace> transform_;
  SpectrumStatistics stats_;
  std::vector<std::complex<double>> F_;
};

inline Options options_from(const SpectrumParams& p) {
  Options o;
  o.grid = int(p.grid);
  o.method = p.method == "exact" ? Method::exact : Method::fast;
  o.tolerance = p.tolerance;
  o.band_edges[0] = p.band_edges.at(0);
  o.band_edges[1] = p.band_edges.at(1);
  return o;
}

// The deck's [spectrum] during a run: after_step() samples every `every` steps inside the strain
// window, finish() writes <dir>/<file> if anything was sampled. Does nothing when disabled.
// state() / restore() carry the accumulators through a checkpoint, so a resumed run ends with
// the spectrum.h5 of the unbroken run (docs/output-format.md, checkpoint /spectrum).
template <class ExecSpace>
class InSituSpectrum {
 public:
  using State = std::map<std::string, std::vector<double>>;
  // The checkpoint entry holding the settings a state was made with (beside the statistics').
  static constexpr const char* kSettings = "settings";

  InSituSpectrum(const SpectrumParams& p, int n_particles, double L, double mass) : p_(p) {
    if (p.enabled) acc_ = std::make_unique<SpectrumAccumulator<ExecSpace>>(n_particles, L, mass, options_from(p));
  }
  bool enabled() const { return bool(acc_); }
  std::int64_t samples() const { return acc_ ? acc_->samples() : 0; }
  void after_step(std::int64_t step, double strain, const System<ExecSpace>& s, const Box& box) {
    if (!acc_ || p_.every <= 0 || step % p_.every != 0) return;
    if (strain < p_.strain_min - 1e-12 || strain > p_.strain_max + 1e-12) return;
    acc_->sample(s, box, strain);
  }
  // Returns the path written, or "" when nothing was sampled.
  std::string finish(const std::string& dir, const std::string& deck_text) const {
    if (!acc_ || acc_->samples() == 0) return "";
    const std::string path = dir + "/" + p_.file;
    acc_->write(path, p_.strain_min, p_.strain_max, deck_text);
    return path;
  }
  const SpectrumAccumulator<ExecSpace>* accumulator() const { return acc_.get(); }

  // Everything to continue: the statistics' state plus kSettings; empty when disabled.
  State state() const {
    if (!acc_) return {};
    State s = acc_->statistics().state();
    s[kSettings] = settings(p_);
    return s;
  }

  // Continue from a checkpoint's state (`from`: the file, for messages). An empty state with the
  // spectrum enabled is the caller's business (a version 1 checkpoint cannot hold one). Throws
  // DeckError naming the [spectrum] key whose value differs from the checkpoint's (a resumed run
  // never mixes samples of two settings), std::invalid_argument on a malformed state.
  void restore(const State& s, const std::string& from) {
    const bool had = !s.empty();
    if (had != enabled())
      throw DeckError(fmt::format("restart: spectrum.enabled is {} in the deck but {} in {}: a resumed run "
                                  "keeps the checkpoint's [spectrum] (set it back, or start a new run in "
                                  "another --out)",
                                  enabled(), had, from),
                      "spectrum.enabled");
    if (!had) return;
    const auto it = s.find(kSettings);
    if (it == s.end() || it->second.size() != settings(p_).size())
      throw std::invalid_argument("spectrum state in " + from + ": no or malformed '" + kSettings + "'");
    const std::vector<double> mine = settings(p_), theirs = it->second;
    const char* names[] = {"grid", "method", "tolerance", "strain_min", "strain_max", "every"};
    for (std::size_t i = 0; i < mine.size(); ++i) {
      if (mine[i] == theirs[i]) continue;
      auto show = [&](double v) {
        return i == 1 ? std::string(v == 0 ? "\"fast\"" : "\"exact\"") : fmt::format("{}", v);
      };
      throw DeckError(fmt::format("restart: spectrum.{} is {} in the deck but {} in {}: a resumed run cannot "
                                  "mix samples of two [spectrum] settings (set it back to {}, or start a new "
                                  "run in another --out)",
                                  names[i], show(mine[i]), show(theirs[i]), from, show(theirs[i])),
                      std::string("spectrum.") + names[i]);
    }
    acc_->restore(s);
  }

 private:
  // grid, method (0 fast, 1 exact), tolerance, strain_min, strain_max, every: the keys that decide
  // which samples are taken and how (file only names the output).
  static std::vector<double> settings(const SpectrumParams& p) {
    return {double(p.grid), p.method == "exact" ? 1.0 : 0.0, p.tolerance, p.strain_min, p.strain_max,
            double(p.every)};
  }

  SpectrumParams p_;
  std::unique_ptr<SpectrumAccumulator<ExecSpace>> acc_;
};

}  // namespace sheardem::spectrum
