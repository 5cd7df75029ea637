// Inputs of `sheardem spectrum` (docs/spectrum.md): LAMMPS text dumps with a tilted box, the
// removal of the mean flow, that a dump and the same configuration in memory give one E(k), and the
// stage on files (spectrum/from_files) sampling every frame as an accumulator fed by hand would.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "core/spectrum_grid.hpp"
#include "deck/deck.hpp"
#include "spectrum/from_files.hpp"
#include "spectrum/input.hpp"
#include "spectrum/spectrum.hpp"

namespace sheardem::spectrum {
namespace {

using Exec = TEST_EXECSPACE;

std::string dump_path(const char* tag) { return std::string("test_spectrum_input_") + tag + "_" + SHEARDEM_TEST_BACKEND + ".dump"; }

// A LAMMPS-style dump: L = 10, tilt xy = -3.2 (offset 6.8), mean flow rate 0.01 (+0.3 uniform).
void write_dump(const std::string& path, std::vector<double>& x, std::vector<double>& y,
                std::vector<double>& cx, std::vector<double>& cy) {
  const double L = 10.0, xy = -3.2, rate = 0.01;
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 0.05);
  std::ofstream out(path);
  out.precision(17);
  for (int frame = 0; frame < 2; ++frame) {
    out << "ITEM: TIMESTEP\n" << 1000 * frame << "\nITEM: NUMBER OF ATOMS\n200\n";
    out << "ITEM: BOX BOUNDS xy xz yz pp pp pp\n";
    // xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy); xlo = -5, ylo = -5
    out << (-5.0 + xy) << " " << 5.0 << " " << xy << "\n-5 5 0\n-0.5 0.5 0\n";
    out << "ITEM: ATOMS id type x y z vx vy vz\n";
    x.clear(); y.clear(); cx.clear(); cy.clear();
    for (int i = 0; i < 200; ++i) {
      const double s = U(g), t = U(g);  // fractional coordinates of the tilted cell
      const double px = -5 + s * L + t * xy, py = -5 + t * L;
      const double vx = N(g), vy = N(g);
      x.push_back(px + 5);
      y.push_back(py + 5);
      cx.push_back(vx);
      cy.push_back(vy);
      out << i + 1 << " 1 " << px << " " << py << " 0 " << (vx + 0.3 + rate * (py + 5)) << " " << vy << " 0\n";
    }
  }
}

TEST(SpectrumInput, ReadsATriclinicLammpsDumpAndRemovesTheMeanFlow) {
  std::vector<double> x, y, cx, cy;
  const std::string path = dump_path("a");
  write_dump(path, x, y, cx, cy);
  auto frames = read_lammps_dump(path);
  ASSERT_EQ(frames.size(), 2u);
  Frame f = frames[1];
  EXPECT_EQ(f.step, 1000);
  EXPECT_DOUBLE_EQ(f.L, 10.0);
  EXPECT_NEAR(f.offset, 6.8, 1e-12);
  for (int i = 0; i < f.size(); ++i) {
    EXPECT_GE(f.x[i], 0.0);
    EXPECT_LT(f.x[i], 10.0);
    EXPECT_GE(f.y[i], 0.0);
    EXPECT_LT(f.y[i], 10.0);
  }
  Frame given = f;
  remove_mean_flow(given, 0.01);
  EXPECT_NEAR(given.rate, 0.01, 0.0);
  remove_mean_flow(f, std::nullopt);
  EXPECT_NEAR(f.rate, 0.01, 2e-3);  // fitted from 200 particles with noise 0.05
  double mx = 0, my = 0;
  for (int i = 0; i < f.size(); ++i) {
    mx += f.vx[i];
    my += f.vy[i];
  }
  EXPECT_NEAR(mx / f.size(), 0.0, 1e-12);
  EXPECT_NEAR(my / f.size(), 0.0, 1e-12);
  std::remove(path.c_str());
}

TEST(SpectrumInput, DumpAndMemoryGiveTheSameSpectrum) {
  std::vector<double> x, y, cx, cy;
  const std::string path = dump_path("b");
  write_dump(path, x, y, cx, cy);
  Frame f = read_lammps_dump(path)[1];
  remove_mean_flow(f, 0.01);
  auto view = [](const std::vector<double>& v) {
    Kokkos::View<double*, typename Exec::memory_space> d("v", v.size());
    auto h = Kokkos::create_mirror_view(d);
    for (std::size_t i = 0; i < v.size(); ++i) h(i) = v[i];
    Kokkos::deep_copy(d, h);
    return d;
  };
  // the particles as generated (unwrapped, in the tilted cell), velocities minus the true uniform part
  double m = 0, mv = 0;
  for (std::size_t i = 0; i < cx.size(); ++i) {
    m += cx[i];
    mv += cy[i];
  }
  for (std::size_t i = 0; i < cx.size(); ++i) {
    cx[i] -= m / cx.size();
    cy[i] -= mv / cy.size();
  }
  Options o;
  o.grid = 8;
  o.method = Method::exact;
  Transform<Exec> t(f.size(), f.L, o);
  const ModeLayout l = mode_layout(8, f.offset, f.L);
  std::vector<std::complex<double>> A, B;
  t.compute(view(f.x), view(f.y), view(f.vx), view(f.vy), l, A);
  t.compute(view(x), view(y), view(cx), view(cy), l, B);
  const auto Ea = energy_map(l, A, 1.0, f.size(), f.L), Eb = energy_map(l, B, 1.0, f.size(), f.L);
  for (std::size_t i = 0; i < Ea.size(); ++i) EXPECT_NEAR(Ea[i], Eb[i], 1e-9 * (1 + Eb[i])) << i;
  std::remove(path.c_str());
}

// `sheardem spectrum` on a dump: both frames sampled, the grid of --k-max from grid.hpp's rule (as
// the deck's), the same mean map as an accumulator given the frames directly; mismatched files rejected.
TEST(SpectrumInput, FromFilesSamplesEveryFrameAsTheAccumulator) {
  std::vector<double> x, y, cx, cy;
  const std::string path = dump_path("d"), other = dump_path("e");
  write_dump(path, x, y, cx, cy);
  FilesRequest r;
  r.files = {path};
  r.out = std::string("test_spectrum_input_d_") + SHEARDEM_TEST_BACKEND + ".h5";
  r.k_max = 2.0 * kPi * 3 / 10.0;  // the lattice wavenumber m = 3 of L = 10: grid 6
  r.method = Method::exact;
  r.rate = 0.01;
  r.quiet = true;
  const FilesResult res = spectrum_from_files(r);
  EXPECT_EQ(res.used, 2);
  EXPECT_EQ(res.skipped, 0);
  EXPECT_EQ(res.n, 200);
  EXPECT_EQ(res.grid, 6);
  EXPECT_EQ(double(res.grid), grid_for_k_max(r.k_max, res.L));
  ASSERT_TRUE(res.statistics);
  EXPECT_EQ(res.statistics->samples(), 2);

  Options o;
  o.grid = 6;
  o.method = Method::exact;
  SpectrumAccumulator<Kokkos::DefaultExecutionSpace> acc(200, 10.0, 1.0, o);
  auto view = [](const std::vector<double>& v) {
    Kokkos::View<double*> d("v", v.size());
    auto h = Kokkos::create_mirror_view(d);
    for (std::size_t i = 0; i < v.size(); ++i) h(i) = v[i];
    Kokkos::deep_copy(d, h);
    return d;
  };
  for (Frame f : read_lammps_dump(path)) {
    remove_mean_flow(f, 0.01);
    acc.sample(view(f.x), view(f.y), view(f.vx), view(f.vy), f.offset, f.strain);
  }
  const auto want = acc.statistics().mean_map(), got = res.statistics->mean_map();
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * (1 + want[i])) << i;

  {  // a second file of another N
    std::ofstream out(other);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 1\n"
        << "ITEM: ATOMS id x y vx vy\n1 1 1 0 0\n2 2 2 0 0\n";
  }
  r.files = {path, other};
  EXPECT_THROW(spectrum_from_files(r), std::invalid_argument);
  r.files = {};
  EXPECT_THROW(spectrum_from_files(r), std::invalid_argument);  // no configuration
  r.files = {path};
  r.k_max = 2.0 * kPi * 2049 / 10.0;  // a grid of 4098 > kMaxGrid
  EXPECT_THROW(spectrum_from_files(r), std::invalid_argument);
  std::remove(path.c_str());
  std::remove(other.c_str());
  std::remove(r.out.c_str());
}

TEST(SpectrumInput, RejectsBrokenDumps) {
  const std::string path = dump_path("c");
  {
    std::ofstream out(path);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 1\n"
        << "ITEM: ATOMS id x y vx\n1 1 1 0\n2 2 2 0\n";
  }
  EXPECT_THROW(read_lammps_dump(path), std::runtime_error);  // no vy
  {
    std::ofstream out(path);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 12\n0 1\n"
        << "ITEM: ATOMS id x y vx vy\n1 1 1 0 0\n2 2 2 0 0\n";
  }
  EXPECT_THROW(read_lammps_dump(path), std::runtime_error);  // not square
  EXPECT_THROW(read_lammps_dump("does-not-exist.dump"), std::runtime_error);
  std::remove(path.c_str());
}

TEST(SpectrumDeck, ReadsValidatesAndRoundTrips) {
  const Params d = parse_deck("", "d");
  EXPECT_FALSE(d.spectrum.enabled);
  EXPECT_EQ(d.spectrum.grid, 64);
  EXPECT_EQ(d.spectrum.every, 100000);  // (2 - 1) / (2.5e-5 * 4e-3) / 100
  const Params p = parse_deck("[spectrum]\nenabled = true\nk_max = 3.0\nmethod = \"exact\"\n"
                              "tolerance = 1e-9\nstrain_min = 0.5\nstrain_max = 1.5\nevery = 7\n", "d");
  EXPECT_TRUE(p.spectrum.enabled);
  EXPECT_EQ(p.spectrum.grid, 2 * std::int64_t(std::ceil(3.0 * p.system.box_length / (2 * kPi))));
  EXPECT_EQ(p.spectrum.method, "exact");
  EXPECT_EQ(p.spectrum.every, 7);
  const Params q = parse_deck(resolved_toml(p), "d");
  EXPECT_EQ(q.spectrum.grid, p.spectrum.grid);
  EXPECT_EQ(q.spectrum.tolerance, p.spectrum.tolerance);
  EXPECT_EQ(q.spectrum.strain_min, p.spectrum.strain_min);
  EXPECT_EQ(q.spectrum.every, p.spectrum.every);
  EXPECT_EQ(resolved_toml(q), resolved_toml(p));
  for (const char* bad : {"[spectrum]\ngrid = 63\n", "[spectrum]\ngrid = 64\nk_max = 2.0\n",
                          "[spectrum]\nstrain_min = 2.0\nstrain_max = 1.0\n", "[spectrum]\nmethod = \"slow\"\n",
                          "[spectrum]\ntolerance = 0\n", "[spectrum]\ngird = 64\n"})
    EXPECT_THROW(parse_deck(bad, "d"), DeckError) << bad;
}

}  // namespace
}  // namespace sheardem::spectrum
