// The static structure factor through the spectrum stage (`sheardem spectrum --field density`,
// spectrum/from_files.hpp): S(k) = |sum_i exp(-i k.r_i)|^2 / N on the stage's lattice, with the same
// shells, bands and errors as E(k). Checks: the exact value for a pair of particles, and the null
// test of an ideal gas (S = 1 at every k != 0, no anisotropy in any band).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "core/constants.hpp"
#include "io/hdf5_file.hpp"
#include "spectrum/from_files.hpp"

namespace sheardem::spectrum {
namespace {

std::string path_of(const char* tag, const char* ext) {
  return std::string("test_structure_factor_") + tag + "_" + SHEARDEM_TEST_BACKEND + ext;
}

// An orthogonal LAMMPS dump of `frames` frames of positions in [0, L)^2 (velocities zero).
void write_dump(const std::string& path, double L, const std::vector<std::vector<double>>& xs,
                const std::vector<std::vector<double>>& ys) {
  std::ofstream out(path);
  out.precision(17);
  for (std::size_t f = 0; f < xs.size(); ++f) {
    out << "ITEM: TIMESTEP\n" << 1000 * f << "\nITEM: NUMBER OF ATOMS\n" << xs[f].size() << "\n";
    out << "ITEM: BOX BOUNDS pp pp pp\n0 " << L << "\n0 " << L << "\n-0.5 0.5\n";
    out << "ITEM: ATOMS id type x y z vx vy vz\n";
    for (std::size_t i = 0; i < xs[f].size(); ++i)
      out << i + 1 << " 1 " << xs[f][i] << " " << ys[f][i] << " 0 0 0 0\n";
  }
}

FilesResult structure_factor(const std::string& dump, const std::string& out, int grid, Method m) {
  FilesRequest r;
  r.files = {dump};
  r.out = out;
  r.grid = grid;
  r.method = m;
  r.rate = 0.0;
  r.quiet = true;
  r.field = "density";
  return spectrum_from_files(r);
}

TEST(StructureFactor, ExactForAPair) {
  // two particles at separation (dx, dy): S(k) = 1 + cos(k . dr) at every k != 0
  const double L = 10.0, dx = 1.3, dy = 0.4;
  std::vector<std::vector<double>> xs{{2.0, 2.0 + dx}}, ys{{3.0, 3.0 + dy}};
  const std::string dump = path_of("pair", ".dump"), out = path_of("pair", ".h5");
  write_dump(dump, L, xs, ys);
  const int grid = 16, K = grid / 2;
  structure_factor(dump, out, grid, Method::exact);
  const auto f = io::H5File::open_read(out);
  EXPECT_EQ(f.read_string_attr("/", "field"), "density");
  const auto E = f.read_2d<double>("/map/E", grid, grid);
  double worst = 0;
  for (int a = -K + 1; a < K; ++a)
    for (int b = -K + 1; b < K; ++b) {
      if (a == 0 && b == 0) continue;
      const double kx = 2 * kPi / L * a, ky = 2 * kPi / L * b;
      worst = std::max(worst, std::abs(E[std::size_t(a + K) * grid + (b + K)] - (1.0 + std::cos(kx * dx + ky * dy))));
    }
  EXPECT_LT(worst, 1e-10);
  std::remove(dump.c_str());
  std::remove(out.c_str());
}

TEST(StructureFactor, IdealGasIsFlatAndIsotropicInEveryBand) {
  // 2048 uniform random points, 40 independent frames: S(k) = 1, A = 0 in every band
  const double L = 40.0;
  std::mt19937_64 g(2024);
  std::uniform_real_distribution<double> U(0, L);
  std::vector<std::vector<double>> xs(40), ys(40);
  for (int f = 0; f < 40; ++f)
    for (int i = 0; i < 2048; ++i) {
      xs[f].push_back(U(g));
      ys[f].push_back(U(g));
    }
  const std::string dump = path_of("gas", ".dump"), out = path_of("gas", ".h5");
  write_dump(dump, L, xs, ys);
  const auto res = structure_factor(dump, out, 40, Method::fast);  // k_max = pi 40 / L = 3.1
  const auto s = res.statistics->summary();
  int off = 0;
  for (std::size_t j = 0; j < s.shells.size(); ++j)
    if (std::abs(s.shells[j] - 1.0) > 4 * s.shells_se[j] + 1e-3) ++off;
  EXPECT_LE(off, 1) << "shells off S = 1 by more than 4 se";
  for (const auto& b : s.anisotropy.bands) {
    if (b.band.empty()) continue;
    EXPECT_NEAR(b.index.A, 0.0, 4 * b.index.se) << b.band.name;
    EXPECT_LT(b.index.se, 0.3) << b.band.name;
  }
  std::remove(dump.c_str());
  std::remove(out.c_str());
}

}  // namespace
}  // namespace sheardem::spectrum
