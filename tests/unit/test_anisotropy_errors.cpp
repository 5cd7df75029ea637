// Honest errors of the spectrum's anisotropy under time correlation (issue 11 item 2): samples made
// here with a known autocorrelation, through SpectrumStatistics (block maps, tau_int, jackknife).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/stats.hpp"
#include "spectrum/statistics.hpp"

namespace sp = sheardem::spectrum;

namespace {

// AR(1) with coefficient rho has tau_int = (1 + rho) / (2 (1 - rho)).
double tau_of(double rho) { return (1 + rho) / (2 * (1 - rho)); }

struct Correlated {
  int grid = 32, samples = 101;
  double rho = 0.8;        // time correlation of everything below
  double sigma_bin = 0.3;  // per-bin log-normal noise
  double sigma_A = 0.05;   // a common anisotropy fluctuation A(t) (correlated over all bins)
  double A0 = 0.1;
};

// One run: E_t(k) = k^-2 (1 + (A0 + dA_t) cos 4t) exp(sigma z_t(k)), dA and z AR(1) in t.
sp::SpectrumStatistics run(const Correlated& c, std::mt19937_64& g) {
  const double L = 50.0;
  const int K = c.grid / 2;
  sp::SpectrumStatistics st(c.grid, L, 1.0, 1000);
  std::normal_distribution<double> Z(0.0, 1.0);
  const double q = std::sqrt(1 - c.rho * c.rho);
  std::vector<double> z(std::size_t(c.grid) * c.grid);
  for (double& v : z) v = Z(g);
  double dA = c.sigma_A * Z(g);
  const auto layout = sp::mode_layout(c.grid, 0.0, L);
  for (int t = 0; t < c.samples; ++t) {
    std::vector<double> E(z.size(), 0.0);
    for (int a = -K; a < K; ++a)
      for (int b = -K; b < K; ++b) {
        const std::size_t i = std::size_t(a + K) * c.grid + (b + K);
        const double n2 = double(a * a + b * b);
        if (n2 == 0) continue;
        // the partner -k shares the value (energy_map is symmetric)
        const std::size_t ip = std::size_t(std::min(K - 1, -a) + K) * c.grid + (std::min(K - 1, -b) + K);
        const std::size_t src = (a > 0 || (a == 0 && b > 0)) ? i : ip;
        E[i] = (1.0 / n2) * (1.0 + (c.A0 + dA) * sp::cos4(a, b)) * std::exp(c.sigma_bin * z[src]);
      }
    st.add(E, layout, 1.0 + 0.01 * t, 0.0, 1.0, -1);
    for (double& v : z) v = c.rho * v + q * Z(g);
    dA = c.rho * dA + q * c.sigma_A * Z(g);
  }
  return st;
}

}  // namespace

TEST(AnisotropyErrors, TauIntOfAnAr1Series) {
  std::mt19937_64 g(5);
  std::normal_distribution<double> Z(0.0, 1.0);
  for (double rho : {0.0, 0.5, 0.8}) {
    double sum = 0;
    const int reps = 50;
    for (int r = 0; r < reps; ++r) {
      std::vector<double> x(2000);
      double v = Z(g);
      for (double& e : x) {
        e = v;
        v = rho * v + std::sqrt(1 - rho * rho) * Z(g);
      }
      sum += sheardem::integrated_autocorrelation_time(x);
    }
    EXPECT_NEAR(sum / reps, tau_of(rho), 0.15 * tau_of(rho) + 0.05) << "rho " << rho;
  }
}

TEST(AnisotropyErrors, BlockSumsMergeAndRoundTrip) {
  sheardem::BlockSums b(3, 4);
  for (int t = 0; t < 11; ++t) b.add({double(t), 1.0, -double(t)});
  EXPECT_EQ(b.samples(), 11);
  EXPECT_EQ(b.block_length(), 4);  // 4 -> merged to 2 of 2 -> 4 of 2 -> merged to 2 of 4 -> ...
  double s = 0;
  for (int k = 0; k < b.blocks(); ++k) s += b.sum(k)[0];
  EXPECT_DOUBLE_EQ(s, 55.0);
  sheardem::BlockSums c;
  c.restore(b.state());
  EXPECT_EQ(c.state(), b.state());
}

// Over an ensemble of independent runs the scatter of the index agrees with the within-run se
// (ratio in [0.6, 1.6]); the naive se over samples (independent samples assumed) would be ~3x too
// small here. Also the run's tau_int is the one put in.
TEST(AnisotropyErrors, WithinRunErrorIsCalibratedUnderTimeCorrelation) {
  std::mt19937_64 g(20261214);
  Correlated c;
  const int runs = 40;
  double sum = 0, sum2 = 0, se2 = 0, tau = 0, fit2 = 0;
  for (int r = 0; r < runs; ++r) {
    const auto st = run(c, g);
    const auto s = st.summary();
    const double A = s.anisotropy.index_j3.A;
    sum += A;
    sum2 += A * A;
    se2 += s.anisotropy.index_j3.se * s.anisotropy.index_j3.se;
    fit2 += s.anisotropy.index_j3_se_fit * s.anisotropy.index_j3_se_fit;
    tau += s.errors.tau_int;
  }
  const double mean = sum / runs, sd = std::sqrt((sum2 - runs * mean * mean) / (runs - 1));
  const double ratio = sd / std::sqrt(se2 / runs);
  std::printf("index %.4f, scatter over runs %.4f, mean quoted se %.4f (fit se alone %.4f): ratio %.2f; "
              "tau_int %.2f (put in %.2f)\n",
              mean, sd, std::sqrt(se2 / runs), std::sqrt(fit2 / runs), ratio, tau / runs, tau_of(c.rho));
  EXPECT_NEAR(mean, c.A0, 3 * sd / std::sqrt(double(runs)) + 0.005);
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.6);
  EXPECT_NEAR(tau / runs, tau_of(c.rho), 0.5 * tau_of(c.rho));
}
