#include "spectrum/nufft.hpp"

#include <fftw3.h>

#include <cmath>
#include <mutex>
#include <new>
#include <stdexcept>

#include "core/constants.hpp"

namespace sheardem::spectrum {

namespace {
// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, Golub-Welsch free).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p1 = z, p0 = 1.0;
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    x[i] = -z;
    x[n - 1 - i] = z;
    w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

std::mutex& fftw_planner_mutex() {  // FFTW's planner is not thread-safe
  static std::mutex m;
  return m;
}
}  // namespace

// Measured relative l2 error of this kernel (sigma = 2, beta = 2.30 w) against the direct sum,
// random particles, any N (bench/bench_spectrum.cpp): err(w) ~= 10^(0.57 - 0.958 w)
// (w = 5: 6e-5, 9: 8.4e-9, 13: 1.3e-12). The width is the smallest with err(w) <= tol / 2.
EsKernel choose_kernel(double tolerance) {
  if (!(tolerance > 0 && tolerance < 1)) throw std::invalid_argument("spectrum: tolerance must be in (0, 1)");
  EsKernel k;
  const double digits = std::log10(2.0 / tolerance);
  k.width = int(std::ceil((digits + 0.57) / 0.958 - 1e-9));
  if (k.width < 2) k.width = 2;
  if (k.width > 16) k.width = 16;
  k.beta = 2.30 * k.width;
  k.oversampling = 2.0;
  k.error_bound = std::pow(10.0, 0.57 - 0.958 * k.width);
  return k;
}

int fft_friendly(int n_min) {
  int n = n_min < 2 ? 2 : n_min;
  if (n % 2) ++n;
  for (;; n += 2) {
    int m = n;
    for (int p : {2, 3, 5})
      while (m % p == 0) m /= p;
    if (m == 1) return n;
  }
}

std::vector<double> kernel_fourier(const EsKernel& kernel, int nf, int k) {
  const int q = 2 * kernel.width + 60;
  std::vector<double> z, wq;
  gauss_legendre(q, z, wq);
  const double half = 0.5 * kernel.width;
  std::vector<double> phi(q);
  for (int j = 0; j < q; ++j) phi[j] = std::exp(kernel.beta * (std::sqrt(1.0 - z[j] * z[j]) - 1.0));
  std::vector<double> out(2 * k + 1);
  for (int n = -k; n <= k; ++n) {
    double s = 0;
    for (int j = 0; j < q; ++j) s += wq[j] * phi[j] * std::cos(2.0 * kPi * n * half * z[j] / nf);
    out[n + k] = half * s;
  }
  return out;
}

Fft2d::Fft2d(int nx, int ny) : nx_(nx), ny_(ny) {
  data_ = static_cast<double*>(fftw_malloc(sizeof(fftw_complex) * std::size_t(nx) * ny));
  if (!data_) throw std::bad_alloc();
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  plan_ = fftw_plan_dft_2d(nx, ny, reinterpret_cast<fftw_complex*>(data_),
                           reinterpret_cast<fftw_complex*>(data_), FFTW_FORWARD, FFTW_ESTIMATE);
  if (!plan_) {
    fftw_free(data_);
    throw std::runtime_error("spectrum: FFTW could not plan the transform");
  }
}

Fft2d::~Fft2d() {
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  }
  fftw_free(data_);
}

void Fft2d::forward() { fftw_execute(static_cast<fftw_plan>(plan_)); }

}  // namespace sheardem::spectrum
