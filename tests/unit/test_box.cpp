// The Lees-Edwards box against geometry: the images of a point j are (x_j + n offset + m L,
// y_j + n L) for integers n, m. minimum_image must pick the nearest of them (when it is nearer
// than L/2, the only case a contact can use), wrap must move a point to one of its own images
// inside [0, L)^2, and the two must agree: a pair's separation does not change when either
// particle is wrapped. Many offsets, including 0, tiny, L/2 and just below L.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "system/box.hpp"

namespace {
using sheardem::Box;

std::vector<double> offsets(double L) {
  return {0.0, 1e-13 * L, 0.1 * L, 0.25 * L, 0.5 * L, 0.5 * L + 1e-9, 0.731 * L, L - 1e-12 * L,
          std::nextafter(L, 0.0), 0.999 * L};
}

// The nearest image of r_i - r_j over n in {-1, 0, 1}, m in {-3..3}, by brute force.
void nearest_image(const Box& b, double dx0, double dy0, double& dx, double& dy) {
  double best = 1e300;
  for (int n = -1; n <= 1; ++n) {
    for (int m = -3; m <= 3; ++m) {
      const double ex = dx0 - n * b.offset - m * b.L, ey = dy0 - n * b.L;
      if (ex * ex + ey * ey < best) {
        best = ex * ex + ey * ey;
        dx = ex;
        dy = ey;
      }
    }
  }
}

TEST(Box, MinimumImageIsTheNearestImageAndAntisymmetric) {
  const double L = 23.7;
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> in_box(0.0, L);
  for (double offset : offsets(L)) {
    const Box b{L, offset, 0.0};
    int near_pairs = 0, across_y = 0;
    for (int t = 0; t < 20000; ++t) {
      const double xi = in_box(gen), yi = in_box(gen), xj = in_box(gen), yj = in_box(gen);
      double dx = xi - xj, dy = yi - yj;
      b.minimum_image(dx, dy);
      ASSERT_LE(std::abs(dy), 0.5 * L) << "offset " << offset;
      ASSERT_LE(std::abs(dx), 0.5 * L * (1 + 1e-15)) << "offset " << offset;
      double ex = 0, ey = 0;
      nearest_image(b, xi - xj, yi - yj, ex, ey);
      if (ex * ex + ey * ey < 0.25 * L * L) {  // a pair a contact could use: must be that image
        ++near_pairs;
        across_y += std::abs(yi - yj) > 0.5 * L;
        ASSERT_NEAR(dx, ex, 1e-12 * L) << "offset " << offset << " pair " << xi << "," << yi << " " << xj << "," << yj;
        ASSERT_NEAR(dy, ey, 1e-12 * L) << "offset " << offset;
      }
      // j seen from i is exactly minus i seen from j (the springs of a pair stay antisymmetric)
      double rx = xj - xi, ry = yj - yi;
      b.minimum_image(rx, ry);
      ASSERT_EQ(rx, -dx) << "offset " << offset;
      ASSERT_EQ(ry, -dy) << "offset " << offset;
    }
    EXPECT_GT(across_y, 1000) << "the sample must cross the sheared boundary";
    EXPECT_GT(near_pairs, 10000);
  }
}

TEST(Box, WrapMovesAPointToOneOfItsImagesInTheBox) {
  const double L = 17.3;
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> step(-0.7 * L, 1.7 * L), far(-4.5 * L, 5.5 * L);
  for (double offset : offsets(L)) {
    const Box b{L, offset, 0.0};
    for (int t = 0; t < 20000; ++t) {
      // mostly one boundary crossing per step; every 10th a jump of several box lengths
      const double x0 = t % 10 ? step(gen) : far(gen), y0 = t % 10 ? step(gen) : far(gen);
      double x = x0, y = y0;
      b.wrap(x, y);
      ASSERT_TRUE(x >= 0.0 && x < L && y >= 0.0 && y < L) << x0 << "," << y0 << " -> " << x << "," << y;
      const double n = std::round((y0 - y) / L);
      ASSERT_NEAR(y0 - n * L, y, 1e-12 * L);
      const double rx = x0 - n * offset - x;  // what is left must be whole box lengths
      ASSERT_NEAR(rx, L * std::round(rx / L), 1e-11 * L) << "offset " << offset << ", " << x0 << "," << y0;
      if (x0 >= 0.0 && x0 < L && y0 >= 0.0 && y0 < L) {
        ASSERT_EQ(x, x0);
        ASSERT_EQ(y, y0);
      }
    }
  }
}

TEST(Box, WrapKeepsEverySeparation) {
  const double L = 19.1;
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> in_box(0.0, L), kick(-1.5, 1.5);
  for (double offset : offsets(L)) {
    const Box b{L, offset, 0.0};
    for (int t = 0; t < 20000; ++t) {
      // j inside, i a short step from a point inside: often across an edge, and across a corner
      const double xj = in_box(gen), yj = in_box(gen);
      const double xi0 = (t % 2 ? in_box(gen) : (t % 4 ? 0.3 : L - 0.3)) + kick(gen);
      const double yi0 = (t % 3 ? (t % 2 ? L - 0.2 : 0.2) : in_box(gen)) + kick(gen);
      double dx0 = xi0 - xj, dy0 = yi0 - yj;
      b.minimum_image(dx0, dy0);
      double xi = xi0, yi = yi0;
      b.wrap(xi, yi);
      double dx = xi - xj, dy = yi - yj;
      b.minimum_image(dx, dy);
      if (dx0 * dx0 + dy0 * dy0 < 0.16 * L * L) {
        ASSERT_NEAR(dx, dx0, 1e-12 * L) << "offset " << offset << ", i " << xi0 << "," << yi0;
        ASSERT_NEAR(dy, dy0, 1e-12 * L) << "offset " << offset;
      }
    }
  }
}

TEST(Box, AdvanceKeepsTheOffsetInRangeForEveryStrain) {
  const double L = 10.0;
  for (double dgamma : {1e-7, 0.3, 0.9999999, 1.0, 2.5, 1e4 + 0.125, -0.3, -2.75}) {
    Box b{L, 0.0, 0.0};
    double strain = 0.0;
    for (int s = 0; s < 100; ++s) {
      b.advance(dgamma);
      strain += dgamma;
      ASSERT_GE(b.offset, 0.0) << dgamma;
      ASSERT_LT(b.offset, L) << dgamma;
    }
    // the offset is the strain times L, modulo L
    const double expected = L * (strain - std::floor(strain));
    const double gap = std::abs(b.offset - expected);
    EXPECT_LT(std::min(gap, L - gap), 1e-7 * L) << "dgamma " << dgamma;
  }
}

}  // namespace

// The wrap's floor (a truncating conversion, so that the host's drift loop vectorizes) is
// std::floor bit for bit: signed zeros, whole numbers, either side of them, tiny, huge (>= 2^52,
// where every double is whole), infinities and NaN.
TEST(Box, FloorOfIsStdFloorInEveryBit) {
  auto bits = [](double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  std::vector<double> a = {0.0, -0.0, 1e-300, -1e-300, 0.5, -0.5, 1.0, -1.0, 2.5, -2.5,
                           std::nextafter(1.0, 0.0), std::nextafter(-1.0, 0.0), std::nextafter(-1.0, -2.0),
                           4503599627370495.5, -4503599627370495.5, 4503599627370496.0, -4503599627370496.0,
                           9.3e18, -9.3e18, 1e300, -1e300, std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                           -std::numeric_limits<double>::denorm_min()};
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int t = 0; t < 100000; ++t) a.push_back(u(gen) * std::pow(10.0, double(t % 13) - 4.0));
  for (double v : a) EXPECT_EQ(bits(Box::floor_of(v)), bits(std::floor(v))) << "a = " << v;
  EXPECT_TRUE(std::isnan(Box::floor_of(std::numeric_limits<double>::quiet_NaN())));
}
