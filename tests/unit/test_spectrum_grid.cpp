// The one k_max -> grid rule (src/core/spectrum_grid.hpp) and its callers: the deck's [spectrum] k_max
// (here) and `sheardem spectrum --k-max` (tests/kernels/test_spectrum_input.cpp, FromFiles...).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "core/spectrum_grid.hpp"
#include "deck/deck.hpp"

namespace sheardem::spectrum {
namespace {

// k_max = 2 pi m / L, however it rounds, is the lattice wavenumber m: grid 2 m. A naive
// 2 ceil(k_max L / (2 pi)) gives 2 (m + 1) for most of these (e.g. L = 70.9, m = 198).
TEST(SpectrumGrid, LatticeWavenumbersGiveTwiceTheirIndex) {
  int rounded_up = 0;
  for (double L : {10.0, 35.449, 70.9, 100.0, 177.245, 354.9}) {
    for (int m = 2; m <= 2048; ++m) {
      const double k = 2.0 * kPi * m / L;
      if (std::ceil(k * L / (2.0 * kPi)) != m) ++rounded_up;
      ASSERT_EQ(grid_for_k_max(k, L), 2.0 * m) << "L = " << L << ", m = " << m;
      // just above the lattice wavenumber: the next one is needed
      ASSERT_EQ(grid_for_k_max(k * (1 + 1e-9), L), 2.0 * (m + 1)) << "L = " << L << ", m = " << m;
      ASSERT_EQ(grid_for_k_max(k * (1 - 1e-9), L), 2.0 * m) << "L = " << L << ", m = " << m;
    }
  }
  EXPECT_GT(rounded_up, 100);  // the slack matters: the cases a naive ceil gets wrong are here
}

TEST(SpectrumGrid, AtLeastFourAndNaNStaysNaN) {
  EXPECT_EQ(grid_for_k_max(1e-6, 10.0), 4.0);
  EXPECT_EQ(grid_for_k_max(2.0 * kPi / 10.0, 10.0), 4.0);  // m = 1: 2, raised to 4
  EXPECT_EQ(grid_for_k_max(2.0 * kPi * 2.5 / 10.0, 10.0), 6.0);
  EXPECT_TRUE(std::isnan(grid_for_k_max(std::nan(""), 10.0)));
  EXPECT_GT(grid_for_k_max(1e300, 10.0), kMaxGrid);  // a double: no int overflow before the check
}

// The deck's grid is the function's, for lattice and off-lattice k_max, and it rejects > 4096.
TEST(SpectrumGrid, TheDeckUsesTheRule) {
  for (int n : {512, 2048, 16384}) {
    const Params base = parse_deck(fmt::format("[system]\nn_particles = {}\n", n), "d");
    const double L = base.system.box_length;
    for (double k : {2.0 * kPi * 7 / L, 2.0 * kPi * 16 / L, 3.2, 0.01}) {
      const Params p = parse_deck(fmt::format("[system]\nn_particles = {}\n[spectrum]\nk_max = {}\n", n, k), "d");
      EXPECT_EQ(double(p.spectrum.grid), grid_for_k_max(k, L)) << "N = " << n << ", k_max = " << k;
    }
    EXPECT_EQ(parse_deck(fmt::format("[system]\nn_particles = {}\n[spectrum]\nk_max = {}\n", n, 2.0 * kPi * 7 / L),
                         "d").spectrum.grid, 14);
    EXPECT_THROW(parse_deck(fmt::format("[system]\nn_particles = {}\n[spectrum]\nk_max = {}\n", n,
                                        2.0 * kPi * 2049 / L), "d"), DeckError);
  }
}

}  // namespace
}  // namespace sheardem::spectrum
