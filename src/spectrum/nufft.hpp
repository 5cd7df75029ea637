// Host-side pieces of the type-1 non-uniform FFT of the spectrum stage (docs/spectrum.md):
// the exponential-of-semicircle (ES) kernel, its parameters chosen from a tolerance, its Fourier
// transform for the deconvolution, FFT-friendly grid sizes, and the 2D FFT behind a small
// interface (FFTW here; cuFFT could replace it). No Kokkos.
#pragma once
#include <complex>
#include <cstdint>
#include <memory>
#include <vector>

namespace sheardem::spectrum {

// psi(t) = exp(beta (sqrt(1 - (2t/w)^2) - 1)) for |t| < w/2 (t in fine-grid units), 0 outside.
struct EsKernel {
  int width = 7;             // w: grid points per axis touched by one particle
  double beta = 16.1;        // shape
  double oversampling = 2.0; // sigma: fine grid / modes
  double error_bound = 0;    // expected relative l2 error 10^(0.57 - 0.958 w) (empirical, docs/spectrum.md)
};

// The smallest w (at most 16) whose measured error 10^(0.57 - 0.958 w) is <= tol / 2, with
// beta = 2.30 w and sigma = 2 (FINUFFT's shape; the fit is from bench/bench_spectrum.cpp).
EsKernel choose_kernel(double tolerance);

// Smallest even n >= n_min whose only prime factors are 2, 3, 5.
int fft_friendly(int n_min);

// psi_hat(n) = int psi(t) exp(-2 pi i n t / nf) dt for n = -k .. k (index n + k), by
// Gauss-Legendre quadrature. Real and even.
std::vector<double> kernel_fourier(const EsKernel& kernel, int nf, int k);

// An in-place forward 2D DFT (sign -1) of an nx x ny row-major complex grid, planned once.
class Fft2d {
 public:
  Fft2d(int nx, int ny);
  ~Fft2d();
  Fft2d(const Fft2d&) = delete;
  Fft2d& operator=(const Fft2d&) = delete;
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  // The buffer the plan works on: 2 nx ny doubles (re, im interleaved), row-major.
  double* data() { return data_; }
  void forward();  // data() <- DFT(data())

 private:
  int nx_, ny_;
  double* data_ = nullptr;
  void* plan_ = nullptr;
};

}  // namespace sheardem::spectrum
