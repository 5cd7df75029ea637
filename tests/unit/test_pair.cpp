// The pair test of system/pair.hpp: the separation is Box::minimum_image's to the bit, the same
// vector negated seen from j, and the contact distance is the radii's sum to the bit (the kernels
// that add 0.5 d_i + 0.5 d_j and those that halve d_i + d_j get the same pairs).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "system/pair.hpp"

namespace {
using sheardem::Box;
using sheardem::contact_distance;
using sheardem::pair_separation;
using sheardem::PairSeparation;

TEST(Pair, SeparationIsTheMinimumImageBitForBitAndAntisymmetric) {
  const double L = 23.7;
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> in_box(0.0, L);
  for (double offset : {0.0, 0.1 * L, 0.5 * L, 0.999 * L}) {
    const Box b{L, offset, 0.0};
    for (int t = 0; t < 5000; ++t) {
      const double xi = in_box(gen), yi = in_box(gen), xj = in_box(gen), yj = in_box(gen);
      double dx = xi - xj, dy = yi - yj;
      b.minimum_image(dx, dy);
      const PairSeparation s = pair_separation(b, xi, yi, xj, yj), r = pair_separation(b, xj, yj, xi, yi);
      ASSERT_EQ(s.dx, dx);
      ASSERT_EQ(s.dy, dy);
      ASSERT_EQ(s.r2(), dx * dx + dy * dy);
      ASSERT_EQ(r.dx, -s.dx);
      ASSERT_EQ(r.dy, -s.dy);
    }
  }
}

TEST(Pair, ContactDistanceIsTheSumOfTheRadiiBitForBit) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> diameter(0.5, 3.0);
  for (int t = 0; t < 100000; ++t) {
    const double di = diameter(gen), dj = diameter(gen);
    ASSERT_EQ(contact_distance(di, dj), 0.5 * di + 0.5 * dj) << di << " " << dj;
  }
  EXPECT_EQ(contact_distance(1.0, 1.4), 1.2);
}

TEST(Pair, WithinIsStrictAndCrossesTheShearedBoundary) {
  const Box b{10.0, 0.0, 0.0};
  const PairSeparation s = pair_separation(b, 1.0, 1.0, 2.0, 1.0);  // exactly 1 apart
  EXPECT_FALSE(s.within(1.0));  // touching at the contact distance: not a contact (the law's r < r_i + r_j)
  EXPECT_TRUE(s.within(std::nextafter(1.0, 2.0)));
  const PairSeparation across = pair_separation(Box{10.0, 3.0, 0.0}, 0.5, 9.8, 7.2, 0.1);  // j's image above: (10.2, 10.1)
  EXPECT_NEAR(across.dy, -0.3, 1e-12);
  EXPECT_NEAR(across.dx, 0.3, 1e-12);
}

}  // namespace
