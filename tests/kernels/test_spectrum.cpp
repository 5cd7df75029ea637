// The spectrum stage (issue 4, docs/spectrum.md): fast vs exact, Lees-Edwards-compatible modes,
// the flat spectrum of uncorrelated velocities, invariances, backends, the output file.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "spectrum/spectrum.hpp"
#include "support/views.hpp"

namespace sheardem::spectrum {
namespace {

using Exec = TEST_EXECSPACE;
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

struct Cloud {
  double L = 10.0;
  std::vector<double> x, y, vx, vy;
  int n() const { return int(x.size()); }
};

Cloud random_cloud(int n, double L, unsigned seed, double sigma = 1.0) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0.0, L);
  std::normal_distribution<double> N(0.0, sigma);
  Cloud c;
  c.L = L;
  for (int i = 0; i < n; ++i) {
    c.x.push_back(U(g));
    c.y.push_back(U(g));
    c.vx.push_back(N(g));
    c.vy.push_back(N(g));
  }
  return c;
}

using sheardem::test::to_view;

template <class E = Exec>
std::vector<std::complex<double>> transform(const Cloud& c, double offset, int grid, Method m,
                                            double tol = 1e-6, double* err = nullptr) {
  Options o;
  o.grid = grid;
  o.method = m;
  o.tolerance = tol;
  Transform<E> t(c.n(), c.L, o);
  std::vector<std::complex<double>> F;
  const ModeLayout l = mode_layout(grid, offset, c.L);
  t.compute(to_view<E>(c.x), to_view<E>(c.y), to_view<E>(c.vx), to_view<E>(c.vy), l, F);
  if (err) *err = t.last_error_estimate();
  return F;
}

double rel_l2(const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += std::norm(a[i] - b[i]);
    den += std::norm(b[i]);
  }
  return std::sqrt(num / den);
}

// Wrap into the LE box with offset s (Box::wrap, the simulator's own).
void wrap_all(Cloud& c, double offset) {
  Box b;
  b.L = c.L;
  b.offset = offset;
  for (int i = 0; i < c.n(); ++i) b.wrap(c.x[i], c.y[i]);
}

TEST(Spectrum, FastMatchesExactForEveryTolerance) {
  Cloud c = random_cloud(700, 17.0, 1);
  const double offset = 0.3137 * c.L;  // non-integer strain
  wrap_all(c, offset);
  const auto exact = transform(c, offset, 32, Method::exact);
  for (double tol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    double est = 0;
    const auto fast = transform(c, offset, 32, Method::fast, tol, &est);
    const double err = rel_l2(fast, exact);
    EXPECT_LT(err, tol) << "tolerance " << tol;
    EXPECT_GE(est, 0.0);
    EXPECT_LT(est, 3 * tol) << "on-line error estimate at tolerance " << tol;
  }
}

TEST(Spectrum, ParticleImagesGiveTheSameTransformNaiveOnesDoNot) {
  // One particle and its Lees-Edwards image (x + s, y + L): the same physical configuration.
  const double L = 8.0, s = 0.41 * L;
  Cloud a, b;
  a.L = b.L = L;
  a.x = {2.3};
  a.y = {7.1};
  b.x = {2.3 + s};
  b.y = {7.1 + L};
  a.vx = b.vx = {1.0};
  a.vy = b.vy = {0.5};
  for (Method m : {Method::exact, Method::fast}) {
    const auto Fa = transform(a, s, 16, m, 1e-10), Fb = transform(b, s, 16, m, 1e-10);
    EXPECT_LT(rel_l2(Fb, Fa), 1e-9);
    // |F| = |c| on every mode, and the phase is exp(-i k.r) at the LE-compatible k.
    const ModeLayout l = mode_layout(16, s, L);
    for (int ax = -l.K; ax <= l.K; ++ax)
      for (int bx = -l.K; bx <= l.K; ++bx) {
        const double kx = kTwoPi / L * ax, ky = kTwoPi / L * (bx + l.shift[ax + l.K] - ax * l.shear);
        const std::complex<double> want =
            std::complex<double>(1.0, 0.5) * std::exp(std::complex<double>(0, -(kx * a.x[0] + ky * a.y[0])));
        ASSERT_LT(std::abs(Fa[l.index(ax, bx)] - want), 1e-8) << ax << " " << bx;
      }
  }
  // The naive transform on k = 2 pi n / L differs between the two images.
  double diff = 0;
  for (int n = -7; n <= 7; ++n)
    for (int m = -7; m <= 7; ++m) {
      auto naive = [&](double x, double y) {
        return std::exp(std::complex<double>(0, -kTwoPi / L * (n * x + m * y)));
      };
      diff = std::max(diff, std::abs(naive(a.x[0], a.y[0]) - naive(b.x[0], b.y[0])));
    }
  EXPECT_GT(diff, 0.5);
}

// Particles on a lattice in sheared coordinates, velocity vx = cos(k0.r) with k0 a LE mode
// written in lab coordinates from the raw offset (s / L = 0.77, so the internal s~ = -0.23 L):
// all power in the lab bin nearest to k0 (and -k0); the naive transform of the wrapped
// positions leaks.
TEST(Spectrum, SingleLeModeLandsInItsBin) {
  const double L = 12.0, s = 0.77 * L;
  const int M = 64, grid = 16, K = grid / 2;
  const int n0x = 6, n0y = 6;  // k0 = (2 pi / L)(6, 6 - 6 * 0.77 = 1.38): nearest lab bin (6, 1)
  const double k0x = kTwoPi / L * n0x, k0y = kTwoPi / L * (n0y - n0x * s / L);
  const int ba = n0x, bb = int(std::lround(n0y - n0x * s / L));
  ASSERT_EQ(bb, 1);
  Cloud c;
  c.L = L;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) {
      const double u = (i + 0.25) / M, v = (j + 0.5) / M;
      c.x.push_back(L * (u + (s / L) * v));
      c.y.push_back(L * v);
      c.vx.push_back(std::cos(k0x * c.x.back() + k0y * c.y.back()));
      c.vy.push_back(0.0);
    }
  wrap_all(c, s);
  const ModeLayout l = mode_layout(grid, s, L);
  for (Method m : {Method::exact, Method::fast}) {
    const auto F = transform(c, s, grid, m, 1e-10);
    const auto E = energy_map(l, F, 1.0, c.n(), L);
    double total = 0;
    for (double e : E) total += e;
    const double in_bins = E[std::size_t(ba + K) * grid + (bb + K)] + E[std::size_t(-ba + K) * grid + (-bb + K)];
    EXPECT_GT(in_bins / total, 1 - 1e-9);
  }
  // naive: plain k = 2 pi n / L on the wrapped positions
  double total = 0, best = 0;
  for (int a = -l.K; a < l.K; ++a)
    for (int b = -l.K; b < l.K; ++b) {
      std::complex<double> f = 0;
      for (int i = 0; i < c.n(); ++i)
        f += c.vx[i] * std::exp(std::complex<double>(0, -kTwoPi / L * (a * c.x[i] + b * c.y[i])));
      total += std::norm(f);
      best = std::max(best, std::norm(f));
    }
  EXPECT_LT(2 * best / total, 0.9) << "the naive transform should leak at non-integer strain";
}

TEST(Spectrum, UncorrelatedVelocitiesGiveAFlatSpectrumLSquaredT) {
  const int grid = 16, samples = 30;
  const double L = 20.0;
  Options o;
  o.grid = grid;
  o.tolerance = 1e-8;
  SpectrumAccumulator<Exec> acc(800, L, 1.0, o);
  double T = 0;
  for (int k = 0; k < samples; ++k) {
    Cloud c = random_cloud(800, L, 100 + k, 0.7);
    const double offset = 0.123 * k * L - std::floor(0.123 * k) * L;
    wrap_all(c, offset);
    acc.sample(to_view<Exec>(c.x), to_view<Exec>(c.y), to_view<Exec>(c.vx), to_view<Exec>(c.vy), offset, 1.0 + 0.01 * k);
    double s2 = 0;
    for (int i = 0; i < c.n(); ++i) s2 += c.vx[i] * c.vx[i] + c.vy[i] * c.vy[i];
    T += 0.5 * s2 / c.n() / samples;
  }
  const auto E = acc.statistics().mean_map();
  const auto se = acc.statistics().map_standard_error();
  double mean = 0, var = 0;
  int bins = 0;
  for (std::size_t i = 0; i < E.size(); ++i) {
    if (i == std::size_t(grid / 2) * grid + grid / 2) continue;  // k = 0
    mean += E[i];
    var += se[i] * se[i];
    ++bins;
  }
  mean /= bins;
  const double se_mean = std::sqrt(var) / bins;  // bins are (nearly) independent; +-k pairs are
  EXPECT_NEAR(mean, L * L * T, 4 * std::sqrt(2.0) * se_mean);
  EXPECT_NEAR(mean / (L * L * T), 1.0, 0.03);
  const auto shells = acc.statistics().shell_mean();
  for (double e : shells) EXPECT_NEAR(e / (L * L * T), 1.0, 0.25);
}

TEST(Spectrum, TranslationLeavesEUnchanged) {
  Cloud c = random_cloud(400, 11.0, 7);
  const double s = 0.77 * c.L;
  wrap_all(c, s);
  Cloud d = c;
  for (int i = 0; i < d.n(); ++i) {
    d.x[i] += 3.3;
    d.y[i] += 5.9;
  }
  wrap_all(d, s);
  const ModeLayout l = mode_layout(16, s, c.L);
  for (Method m : {Method::exact, Method::fast}) {
    const auto E1 = energy_map(l, transform(c, s, 16, m, 1e-10), 1.0, c.n(), c.L);
    const auto E2 = energy_map(l, transform(d, s, 16, m, 1e-10), 1.0, c.n(), c.L);
    double num = 0, den = 0;
    for (std::size_t i = 0; i < E1.size(); ++i) {
      num += (E1[i] - E2[i]) * (E1[i] - E2[i]);
      den += E1[i] * E1[i];
    }
    EXPECT_LT(std::sqrt(num / den), 1e-9);
  }
}

TEST(Spectrum, QuarterTurnRotatesE) {
  Cloud c = random_cloud(400, 9.0, 3);
  Cloud r = c;
  for (int i = 0; i < c.n(); ++i) {  // r' = R r, v' = R v, R(x, y) = (-y, x)
    r.x[i] = c.L - c.y[i];
    r.y[i] = c.x[i];
    r.vx[i] = -c.vy[i];
    r.vy[i] = c.vx[i];
  }
  wrap_all(r, 0.0);
  const int grid = 16, K = grid / 2;
  const ModeLayout l = mode_layout(grid, 0.0, c.L);
  const auto E = energy_map(l, transform(c, 0.0, grid, Method::fast, 1e-10), 1.0, c.n(), c.L);
  const auto Er = energy_map(l, transform(r, 0.0, grid, Method::fast, 1e-10), 1.0, c.n(), c.L);
  double worst = 0, scale = 0;
  for (int a = -K + 1; a < K; ++a)
    for (int b = -K + 1; b < K; ++b) {  // E'(k) = E(R^-1 k): E'(a, b) = E(b, -a)
      const double e1 = Er[std::size_t(a + K) * grid + (b + K)], e0 = E[std::size_t(b + K) * grid + (-a + K)];
      worst = std::max(worst, std::fabs(e1 - e0));
      scale = std::max(scale, e0);
    }
  EXPECT_LT(worst / scale, 1e-9);
}

#if defined(KOKKOS_ENABLE_SERIAL)
TEST(Spectrum, SameAsSerial) {
  Cloud c = random_cloud(1000, 15.0, 11);
  const double s = 0.58 * c.L;
  wrap_all(c, s);
  for (Method m : {Method::exact, Method::fast}) {
    const auto a = transform<Exec>(c, s, 32, m, 1e-9);
    const auto b = transform<Kokkos::Serial>(c, s, 32, m, 1e-9);
    EXPECT_LT(rel_l2(a, b), 1e-13) << "stated tolerance: 1e-13 relative (atomic summation order)";
  }
}
#endif

TEST(Spectrum, WritesTheDocumentedFile) {
  Options o;
  o.grid = 8;
  SpectrumAccumulator<Exec> acc(50, 6.0, 1.0, o);
  for (int k = 0; k < 3; ++k) {
    Cloud c = random_cloud(50, 6.0, 40 + k);
    acc.sample(to_view<Exec>(c.x), to_view<Exec>(c.y), to_view<Exec>(c.vx), to_view<Exec>(c.vy), 0.2 * k, 1.0 + k);
  }
  const std::string path = std::string("test_spectrum_") + SHEARDEM_TEST_BACKEND + ".h5";
  acc.write(path, 1.0, 2.0, "test");
  io::H5File f = io::H5File::open_read(path);
  EXPECT_EQ(f.read_string_attr("/", "format"), "sheardem-spectrum");
  EXPECT_EQ(f.read_attr<std::int64_t>("/", "n_samples"), 3);
  EXPECT_EQ(f.read_2d<double>("/map/E", 8, 8).size(), 64u);
  EXPECT_EQ(f.read_1d<double>("/shells/E").size(), 3u);
  EXPECT_EQ(f.read_2d<double>("/shells/harmonic_cos", 3, 9).size(), 27u);
  EXPECT_GE(f.read_attr<double>("/", "error_estimate"), 0.0);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace sheardem::spectrum
