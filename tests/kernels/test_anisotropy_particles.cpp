// Null and planted tests of the spectrum stage's anisotropy (issue 11), end to end: particles at
// uniform random positions carrying a seeded Gaussian random velocity field of known spectrum
// E0(|k|) (1 + A0 cos 4t), built here on the Lees-Edwards-compatible modes of the offset s, through
// SpectrumAccumulator (NUFFT, binning, mean map) to the fitted index.
//
// What the stage must see: random positions add a flat (isotropic) floor to the measured map,
//   <E(k)> ~ (N - 1) S(k) + 2 sum_m S(m),
// so an isotropic field gives A = 0 exactly and a planted one the A of that expected map (less
// than A0 where the floor matters); the expected map is fitted noise-free for the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "spectrum/spectrum.hpp"
#include "support/views.hpp"

namespace sheardem::spectrum {
namespace {

using Exec = TEST_EXECSPACE;
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

using Radial = std::function<double(double)>;  // S(|n|), n in units of 2 pi / L
struct Shape {
  const char* name;
  Radial S;
};
const Shape kShapes[] = {{"flat", [](double) { return 1.0; }},
                         {"lorentzian", [](double n) { return 1.0 / (1.0 + (n / 6.0) * (n / 6.0)); }},
                         {"k^-1", [](double n) { return 1.0 / n; }},
                         {"k^-2", [](double n) { return 1.0 / (n * n); }}};

using sheardem::test::to_view;

struct Scene {
  int n = 2048, grid = 32, frames = 16;
  double L = 40.0, offset_fraction = 0.0, A0 = 0.0;
  Radial S;
};

// The field's modes: n_x = 0 .. K, n_y over the range that feeds the lab grid (half plane),
// k = (n_x, n_y - n_x s/L); power S(|k|)(1 + A0 cos 4t) per component.
struct Mode {
  int nx, ny;
  double kx, ky, power;
};
std::vector<Mode> field_modes(const Scene& s) {
  const ModeLayout l = mode_layout(s.grid, s.offset_fraction * s.L, s.L);
  const int K = s.grid / 2, Ky = K + l.max_shift() + 1;
  std::vector<Mode> m;
  for (int nx = 0; nx <= K; ++nx)
    for (int ny = -Ky; ny <= Ky; ++ny) {
      if (nx == 0 && ny <= 0) continue;
      const double kx = nx, ky = ny - nx * l.shear;
      const double r = std::hypot(kx, ky);
      if (r > K + 0.5) continue;  // beyond the fitted shells a mode would only raise the floor
      m.push_back({nx, ny, kx, ky, s.S(r) * (1.0 + s.A0 * cos4(kx, ky))});
    }
  return m;
}

struct Outcome {
  SpectrumSummary measured;
  AnisotropyFit truth;  // the expected map, noise-free
};

Outcome run_scene(const Scene& s, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> Z(0.0, 1.0);
  const double shear = mode_layout(s.grid, s.offset_fraction * s.L, s.L).shear;
  const auto modes = field_modes(s);
  Options o;
  o.grid = s.grid;
  o.tolerance = 1e-8;
  SpectrumAccumulator<Exec> acc(s.n, s.L, 1.0, o);
  std::vector<double> x(s.n), y(s.n), vx(s.n), vy(s.n);
  for (int f = 0; f < s.frames; ++f) {
    // positions uniform in the square; sheared unit coordinates u, v with k.r = 2 pi (n_x u + n_y v)
    std::vector<std::complex<double>> eu(s.n), ev(s.n);
    for (int i = 0; i < s.n; ++i) {
      x[i] = U(g) * s.L;
      y[i] = U(g) * s.L;
      const double u = (x[i] - shear * y[i]) / s.L, v = y[i] / s.L;
      eu[i] = std::polar(1.0, kTwoPi * u);
      ev[i] = std::polar(1.0, kTwoPi * v);
      vx[i] = vy[i] = 0.0;
    }
    // v(r) = sum_m a_m cos(k.r) + b_m sin(k.r), a, b ~ N(0, power): powers of e^{2 pi i u}, e^{2 pi i v}
    std::vector<double> ax(modes.size()), bx(modes.size()), ay(modes.size()), by(modes.size());
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const double sd = std::sqrt(modes[m].power);
      ax[m] = sd * Z(g);
      bx[m] = sd * Z(g);
      ay[m] = sd * Z(g);
      by[m] = sd * Z(g);
    }
    const int K = s.grid / 2;
    for (int i = 0; i < s.n; ++i) {
      std::vector<std::complex<double>> pu(K + 1);
      pu[0] = 1.0;
      for (int a = 1; a <= K; ++a) pu[a] = pu[a - 1] * eu[i];
      double sx = 0, sy = 0;
      std::size_t m = 0;
      while (m < modes.size()) {
        const int nx = modes[m].nx;
        // run of equal nx: ny increases by one; start phase e^{2 pi i ny v}
        std::complex<double> ph = pu[nx] * std::pow(ev[i], double(modes[m].ny));
        for (; m < modes.size() && modes[m].nx == nx; ++m) {
          sx += ax[m] * ph.real() + bx[m] * ph.imag();
          sy += ay[m] * ph.real() + by[m] * ph.imag();
          ph *= ev[i];
        }
      }
      vx[i] = sx;
      vy[i] = sy;
    }
    acc.sample(to_view<Exec>(x), to_view<Exec>(y), to_view<Exec>(vx), to_view<Exec>(vy), s.offset_fraction * s.L,
               1.0 + 0.01 * f);
  }
  Outcome out;
  out.measured = acc.statistics().summary();
  // the expected map: (N - 1) S(k_eff)(1 + A0 c) + 2 sum_m power_m, in any units
  double floor = 0;
  for (const auto& m : modes) floor += 2.0 * m.power;
  const ModeLayout l = mode_layout(s.grid, s.offset_fraction * s.L, s.L);
  const int K = s.grid / 2;
  std::vector<double> E(std::size_t(s.grid) * s.grid, 1.0), shift(s.grid);
  for (int a = -K; a < K; ++a) {
    shift[a + K] = l.shift[a + K] - a * l.shear;
    for (int b = -K; b < K; ++b) {
      const double kx = a, ky = b + shift[a + K];
      const double r = std::hypot(kx, ky);
      if (r > 0) E[std::size_t(a + K) * s.grid + (b + K)] = (s.n - 1) * s.S(r) * (1.0 + s.A0 * cos4(kx, ky)) + floor;
    }
  }
  out.truth = fit_anisotropy(half_plane_bins(E, s.grid, shift));
  return out;
}

int frames_for(int grid) { return grid == 32 ? 64 : grid == 64 ? 16 : 6; }

// Under AddressSanitizer (CI's Debug build) the field synthesis is ~20x slower: grid 32 only there.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kGrids[] = {32};
#else
constexpr int kGrids[] = {32, 64, 128};
#endif

}  // namespace

// Isotropic fields of four shapes on three grids, Lees-Edwards offsets 0 and 0.37 L: the index is
// consistent with 0 (3 se) and below 0.02. (The legacy ratio 2<E cos4t>/<E> gives up to +0.8 here.)
TEST(AnisotropyParticles, IsotropicFieldsGiveNoQuadrupole) {
  // The estimator is host code and the transform is tested on every backend elsewhere: this sweep
  // of 24 scenes runs once, on Serial.
  if (std::string(SHEARDEM_TEST_BACKEND) != "Serial") GTEST_SKIP() << "runs on Serial only";
  std::uint64_t seed = 11;
  for (const auto& shape : kShapes)
    for (int grid : kGrids)
      for (double off : {0.0, 0.37}) {
        Scene s;
        s.grid = grid;
        s.frames = frames_for(grid);
        s.offset_fraction = off;
        s.S = shape.S;
        const Outcome r = run_scene(s, seed++);
        const auto& an = r.measured.anisotropy;
        std::printf("null %-10s grid %3d offset %.2f L: A = %+.4f +- %.4f (legacy %+.4f), truth %+.1e\n", shape.name,
                    grid, off, an.index_j3.A, an.index_j3.se, an.legacy.A, r.truth.index_j3.A);
        SCOPED_TRACE(std::string(shape.name) + " grid " + std::to_string(grid) + " offset " + std::to_string(off));
        EXPECT_NEAR(r.truth.index_j3.A, 0.0, 1e-4);  // the fit's own bias on a noise-free map
        EXPECT_LT(std::fabs(an.index_j3.A), 3.0 * an.index_j3.se);
        EXPECT_LT(std::fabs(an.index_j3.A), 0.02);
      }
}

// Planted E0(|k|)(1 + A0 cos 4t), A0 = 0.1 and 0.3: recovered within 3 se of the expected map's
// index, which is A0 diluted by the isotropic floor of random positions (printed beside A0; kept
// small with N = 8192 disks for the ~400 modes of grid 32).
TEST(AnisotropyParticles, PlantedQuadrupoleIsRecovered) {
  std::uint64_t seed = 101;
  for (const auto& shape : kShapes)
    for (double A0 : {0.1, 0.3}) {
      Scene s;
      s.n = 8192;
      s.grid = 32;
      s.frames = 32;
      s.offset_fraction = 0.37;
      s.A0 = A0;
      s.S = shape.S;
      const Outcome r = run_scene(s, seed++);
      const auto& an = r.measured.anisotropy;
      std::printf("planted %-10s A0 %.1f: A = %+.4f +- %.4f, expected-map truth %+.4f (legacy %+.4f)\n", shape.name,
                  A0, an.index_j3.A, an.index_j3.se, r.truth.index_j3.A, an.legacy.A);
      SCOPED_TRACE(std::string(shape.name) + " A0 " + std::to_string(A0));
      EXPECT_LT(std::fabs(an.index_j3.A - r.truth.index_j3.A), 3.0 * an.index_j3.se);
      EXPECT_GT(r.truth.index_j3.A, 0.6 * A0);  // the floor dilutes, it does not erase
      EXPECT_LT(r.truth.index_j3.A, A0 + 1e-9);
    }
}

}  // namespace sheardem::spectrum
