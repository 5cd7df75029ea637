// The lattice-unbiased anisotropy estimator (src/spectrum/anisotropy.hpp) on maps made here:
// noise-free isotropic and planted maps (the bias), and noisy mean maps of a known model (the
// pulls and the calibration of its standard errors).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "spectrum/anisotropy.hpp"

namespace sp = sheardem::spectrum;

namespace {

using Radial = std::function<double(double)>;  // E0(|n|)

struct Shape {
  std::string name;
  Radial E0;
};

std::vector<Shape> shapes() {
  return {{"flat", [](double) { return 1.0; }},
          {"lorentzian", [](double n) { return 1.0 / (1.0 + (n / 6.0) * (n / 6.0)); }},
          {"k^-1", [](double n) { return 1.0 / n; }},
          {"k^-2", [](double n) { return 1.0 / (n * n); }}};
}

// E0(|n|) (1 + A0 cos 4t) on the spectrum grid (a, b = -K .. K-1).
std::vector<double> planted_map(int grid, const Radial& E0, double A0) {
  const int K = grid / 2;
  std::vector<double> E(std::size_t(grid) * grid, 0.0);
  for (int a = -K; a < K; ++a)
    for (int b = -K; b < K; ++b) {
      const double n = std::hypot(double(a), double(b));
      E[std::size_t(a + K) * grid + (b + K)] = n > 0 ? E0(n) * (1.0 + A0 * sp::cos4(a, b)) : 0.0;
    }
  return E;
}

// The mean of `samples` noisy maps: each bin of each sample is the model times a Gamma(2, 1/2)
// variate (E of a Gaussian field: the mean of |F(k)|^2 and |F(-k)|^2, each exponential); the two
// half-plane partners share their value as in energy_map.
std::vector<double> noisy_mean_map(int grid, const Radial& E0, double A0, int samples, std::mt19937_64& rng) {
  const int K = grid / 2;
  const std::vector<double> model = planted_map(grid, E0, A0);
  std::vector<double> E(model.size(), 0.0);
  std::gamma_distribution<double> gamma(2.0, 0.5);
  for (int s = 0; s < samples; ++s)
    for (int a = -K; a < K; ++a)
      for (int b = -K; b < K; ++b) {
        if (a < 0 || (a == 0 && b <= 0)) continue;
        const double g = gamma(rng) / samples;
        const std::size_t i = std::size_t(a + K) * grid + (b + K);
        E[i] += model[i] * g;
        if (-a >= -K && -b >= -K) E[std::size_t(-a + K) * grid + (-b + K)] += model[i] * g;
      }
  return E;
}

}  // namespace

TEST(Anisotropy, Cos4OnTheLattice) {
  EXPECT_DOUBLE_EQ(sp::cos4(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(sp::cos4(0, 3), 1.0);
  EXPECT_DOUBLE_EQ(sp::cos4(2, 2), -1.0);
  EXPECT_NEAR(sp::cos4(3, 4), std::cos(4 * std::atan2(4.0, 3.0)), 1e-15);
}

TEST(Anisotropy, HalfPlaneShells) {
  const auto m = sp::half_plane_bins(planted_map(32, shapes()[0].E0, 0.0), 32);
  EXPECT_EQ(m.shells, 15);
  int shell1 = 0;
  for (const auto& b : m.bins) {
    EXPECT_TRUE(b.nx > 0 || (b.nx == 0 && b.ny > 0));
    shell1 += b.shell == 1;
  }
  EXPECT_EQ(shell1, 4);  // (1,0), (0,1), (1,1), (1,-1)
}

// The lattice bias: on noise-free isotropic maps the index is 0, on planted ones A0, for every
// shape and grid (the legacy ratio 2<E cos4t>/<E> is off by up to +0.8 on these maps).
TEST(Anisotropy, NoiseFreeMapsHaveNoLatticeBias) {
  for (const auto& s : shapes())
    for (int grid : {32, 64, 128})
      for (double A0 : {0.0, 0.1, 0.3}) {
        const auto fit = sp::fit_anisotropy(sp::half_plane_bins(planted_map(grid, s.E0, A0), grid));
        SCOPED_TRACE(s.name + " grid " + std::to_string(grid) + " A0 " + std::to_string(A0));
        EXPECT_TRUE(fit.converged);
        EXPECT_NEAR(fit.index_j3.A, A0, A0 == 0.0 ? 0.003 : 0.005);
        EXPECT_NEAR(fit.index_j1.A, A0, 0.01);
        EXPECT_NEAR(fit.A[0], A0, 0.05);  // shell 1 leans on the smoothness of the radial part
      }
}

// Noisy mean maps: the per-shell pulls (A_j - A0) / se_j have unit spread, the index is within
// 3 se of A0, and its se agrees with the scatter over independent maps (calibration).
TEST(Anisotropy, PullsAndCalibrationOnNoisyMaps) {
  std::mt19937_64 rng(20261214);
  for (const auto& s : shapes())
    for (double A0 : {0.0, 0.3}) {
      const int grid = 64, reps = 40;
      double sum = 0, sum2 = 0, se2 = 0, pull2 = 0;
      int npull = 0;
      for (int r = 0; r < reps; ++r) {
        const auto fit = sp::fit_anisotropy(sp::half_plane_bins(noisy_mean_map(grid, s.E0, A0, 20, rng), grid));
        sum += fit.index_j3.A;
        sum2 += fit.index_j3.A * fit.index_j3.A;
        se2 += fit.index_j3.se * fit.index_j3.se;
        for (int j = 3; j <= fit.shells; ++j) {
          const double p = (fit.A[j - 1] - A0) / fit.A_se[j - 1];
          pull2 += p * p;
          ++npull;
        }
      }
      const double mean = sum / reps, sd = std::sqrt((sum2 - reps * mean * mean) / (reps - 1));
      const double se = std::sqrt(se2 / reps), pull_sd = std::sqrt(pull2 / npull);
      SCOPED_TRACE(s.name + " A0 " + std::to_string(A0));
      EXPECT_NEAR(mean, A0, 3 * sd / std::sqrt(double(reps)) + 0.003);
      EXPECT_GT(sd / se, 0.7);
      EXPECT_LT(sd / se, 1.4);
      EXPECT_GT(pull_sd, 0.85);
      EXPECT_LT(pull_sd, 1.2);
    }
}

TEST(Anisotropy, EqualRadiusCrossCheck) {
  for (const auto& s : shapes())
    for (double A0 : {0.0, 0.3}) {
      const auto m = sp::half_plane_bins(planted_map(64, s.E0, A0), 64);
      const auto x = sp::equal_radius_index(m, 5);
      SCOPED_TRACE(s.name);
      EXPECT_NEAR(x.A, A0, 1e-9);  // exact: equal |n| removes the radial part whatever it is
    }
}

TEST(Anisotropy, EqualRadiusCrossCheckAtThePapersGridIsFast) {
  // grid 362 (N = 131072, k_max 3.2): ~4000 groups of equal |n|^2. The joint fit with a dense solve
  // over the group intercepts took minutes per spectrum summary (issue 25); profiled, it is O(bins).
  const auto m = sp::half_plane_bins(planted_map(362, shapes()[1].E0, 0.2), 362);
  const auto t0 = std::chrono::steady_clock::now();
  const auto x = sp::equal_radius_index(m, 5);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(x.A, 0.2, 1e-9);
  EXPECT_LT(s, 5.0);
  std::printf("grid 362 cross-check: %.3f s\n", s);
}

TEST(Anisotropy, BadMapsAreRefusedWithTheBin) {
  auto E = planted_map(32, shapes()[3].E0, 0.0);
  E[std::size_t(16 + 2) * 32 + (16 + 1)] = 0.0;  // bin (2, 1)
  try {
    sp::fit_anisotropy(sp::half_plane_bins(E, 32));
    FAIL() << "a zero bin was fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(2, 1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sp::half_plane_bins(std::vector<double>(10, 1.0), 32), std::invalid_argument);
}
