// The fluctuation spectrum (issue 12): at eps = 0 the sheared-wave-vector solver's steady
// covariance equals the solution of the Lyapunov equation L C + C L^H + N = 0, solved here
// independently by vectorisation, (I x L + conj(L) x I) vec C = -vec N.
#include <gtest/gtest.h>

#include <cmath>

#include "theory/fluctuation.hpp"

namespace sheardem::theory {
namespace {

Mat4 lyapunov_by_kronecker(const Mat4& L, const Mat4& N) {
  Eigen::Matrix<cplx, 16, 16> K;
  const Mat4 I = Mat4::Identity();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) K.block<4, 4>(4 * a, 4 * b) = I(a, b) * L + std::conj(L(a, b)) * I;
  Eigen::Matrix<cplx, 16, 1> n;
  for (int j = 0; j < 4; ++j) n.segment<4>(4 * j) = N.col(j);
  const Eigen::Matrix<cplx, 16, 1> x = K.partialPivLu().solve(-n);
  Mat4 C;
  for (int j = 0; j < 4; ++j) C.col(j) = x.segment<4>(4 * j);
  return C;
}

TEST(TheoryFluctuation, AtZeroShearTheCovarianceIsTheLyapunovSolution) {
  ClosureSpec s;
  s.contact = Contact::frictional;
  Coefficients c = homogeneous_coefficients(s, 0.84, 2.5e-5);
  c.eps = 0;  // L = L0 + the omega block, k fixed
  const NoiseSpec noise{Noise::fdt_shear_stress, 0.7};
  for (double k : {0.02, 0.1, 0.6})
    for (double t : {0.0, 0.4, 0.7854}) {
      const double kx = k * std::cos(t), ky = k * std::sin(t);
      SCOPED_TRACE("k = " + std::to_string(k) + ", angle " + std::to_string(t));
      const SteadyCovariance got = steady_covariance(c, noise, kx, ky);
      ASSERT_TRUE(got.converged);
      const Mat4 want = lyapunov_by_kronecker(hydro_matrix(c, kx, ky), noise_covariance(noise, c, kx, ky));
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const double scale = std::sqrt(std::abs(want(i, i) * want(j, j)));
          EXPECT_LT(std::abs(got.C(i, j) - want(i, j)), 1e-7 * scale) << i << "," << j;
        }
    }
}

TEST(TheoryFluctuation, FdtNoiseGivesEquipartitionInTheViscousBlock) {
  // Pressure coupling through p_phi only (p0 = p_theta = 0, no omega, eps = 0) is in detailed
  // balance: C = diag(phi0 theta0 / p_phi, theta0^2 / phi0, theta0 / phi0, theta0 / phi0).
  Coefficients c;
  c.phi0 = 0.8, c.theta0 = 0.3, c.eta0 = 1.2, c.xi0 = 0.4, c.kappa0 = 0.5, c.p_phi = 0.5;
  const SteadyCovariance got = steady_covariance(c, {Noise::fdt, 1}, 0.3, 0.2);
  ASSERT_TRUE(got.converged);
  EXPECT_NEAR(got.C(0, 0).real(), c.phi0 * c.theta0 / c.p_phi, 1e-9);
  EXPECT_NEAR(got.C(1, 1).real(), c.theta0 * c.theta0 / c.phi0, 1e-9);
  EXPECT_NEAR(got.C(2, 2).real(), c.theta0 / c.phi0, 1e-9);
  EXPECT_NEAR(got.C(3, 3).real(), c.theta0 / c.phi0, 1e-9);
  EXPECT_NEAR(fluctuation_E(c, got.C, 10.0), 100 * c.theta0, 1e-7);
}

}  // namespace
}  // namespace sheardem::theory
