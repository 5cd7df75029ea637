// Theory stage, modes: zeroth-order eigenvalues and eigenvectors (Appendix C), the first-order
// matrix Pi (D7/D8), a_n^(l) and Table I, Eqs. (6)-(8), the mode spectra E_l.
#include <gtest/gtest.h>

#include <cmath>

#include "theory/modes.hpp"

namespace sheardem::theory {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An O(1) coefficient set (no physical meaning), so every term of L0 and L1 matters and the
// small-k regime is k << 1. R = 0.81*0.6*0.9/(0.5*J^2) < 1.
Coefficients generic(double eps = 1e-3) {
  Coefficients c;
  c.phi0 = 0.84, c.theta0 = 1, c.eps = eps;
  c.p0 = 1.3, c.p_phi = 0.9, c.p_theta = 2.1;
  c.eta0 = 0.5, c.eta_phi = 0.7, c.eta_theta = 0.35;
  c.xi0 = 0.25, c.kappa0 = 0.6;
  return c;
}

double max_abs(const Mat4& m) { return m.cwiseAbs().maxCoeff(); }

TEST(TheoryModes, HydroMatrixSplitsIntoL0L1L2) {  // (B23) with omega = eps^2 Omega
  Coefficients c = generic(0.01);
  c.omega_phi = 3e-5, c.omega_theta = -2e-4;
  const Mat4 L = hydro_matrix(c, 0.3, -0.7);
  const Mat4 S = L0_matrix(c, 0.3, -0.7) + c.eps * L1_matrix(c, 0.3, -0.7) +
                 c.eps * c.eps * L2_matrix(c);
  EXPECT_LT(max_abs(L - S), 1e-15);
}

TEST(TheoryModes, ZerothOrderVectorsAreOrthonormal) {  // (C36), (D6): Psi0^-1 Psi0 = I
  const Coefficients c = generic();
  for (double ang : {0.1, 0.7, 1.3, 2.9, 4.4}) {
    const double kx = 0.2 * std::cos(ang), ky = 0.2 * std::sin(ang);
    EXPECT_LT(max_abs(psi0_inv(c, kx, ky) * psi0(c, kx, ky) - Mat4::Identity()), 1e-14) << ang;
    EXPECT_LT(max_abs(psi0(c, kx, ky) * psi0_inv(c, kx, ky) - Mat4::Identity()), 1e-14) << ang;
  }
}

// Eigenvalues of L0 vs C32-C35: mode 2 is exact, mode 1 errs at O(k^4), modes 3, 4 at O(k^3).
TEST(TheoryModes, NumericalEigenvaluesMatchSmallK) {
  const Coefficients c = generic();
  const double ang = 0.4;
  std::array<double, 4> err_prev{};
  for (int i = 0; i < 5; ++i) {
    const double k = 0.08 / std::pow(2.0, i);
    const auto num = numerical_L0_modes(c, k * std::cos(ang), k * std::sin(ang));
    const auto ref = small_k_eigenvalues(c, k * std::cos(ang), k * std::sin(ang));
    std::array<double, 4> err{};
    for (int l = 0; l < 4; ++l) err[l] = std::abs(num.lambda[l] - ref[l]);
    EXPECT_LT(err[1], 1e-13 * k * k);
    if (i > 0) {
      EXPECT_NEAR(std::log2(err_prev[0] / err[0]), 4.0, 0.2) << "mode 1, k = " << k;
      EXPECT_NEAR(std::log2(err_prev[2] / err[2]), 3.0, 0.2) << "mode 3, k = " << k;
      EXPECT_NEAR(std::log2(err_prev[3] / err[3]), 3.0, 0.2) << "mode 4, k = " << k;
    }
    err_prev = err;
  }
}

TEST(TheoryModes, NumericalEigenvectorsApproachPsi0) {  // (C10)-(C13) as k -> 0
  const Coefficients c = generic();
  const double kx = 1e-4 * std::cos(1.1), ky = 1e-4 * std::sin(1.1);
  const auto num = numerical_L0_modes(c, kx, ky);
  const Mat4 P = psi0(c, kx, ky);
  for (int l = 0; l < 4; ++l) {
    // compare directions: |<v, w>| / (|v| |w|) -> 1
    const double cosine = std::abs(num.right.col(l).dot(P.col(l))) / P.col(l).norm();
    EXPECT_NEAR(cosine, 1.0, 1e-6) << "mode " << l + 1;
  }
}

TEST(TheoryModes, PiNumericalMatchesD8EntryByEntry) {
  const Coefficients c = generic();
  for (double ang : {0.3, 1.0, 2.2, 3.7, 5.5}) {
    const double kx = 0.15 * std::cos(ang), ky = 0.15 * std::sin(ang);
    const Mat4 num = pi_numerical(c, kx, ky, 1e-5);
    const Mat4 cf = pi_closed_form(c, kx, ky);
    for (int n = 0; n < 4; ++n)
      for (int l = 0; l < 4; ++l)
        EXPECT_LT(std::abs(num(n, l) - cf(n, l)), 1e-8)
            << "Pi(" << n + 1 << "," << l + 1 << ") at angle " << ang << ": numerical "
            << num(n, l) << " vs D8 " << cf(n, l);
  }
}

TEST(TheoryModes, TableOneMatchesCoefficientsFromPi) {
  const Coefficients c = generic();
  for (double ang : {0.3, 1.0, 2.2, 3.7}) {
    for (double k : {0.05, 0.4}) {
      const double kx = k * std::cos(ang), ky = k * std::sin(ang);
      const Mat4 a = a_coefficients(pi_numerical(c, kx, ky), small_k_eigenvalues(c, kx, ky));
      const Mat4 t = table_one(c, kx, ky);
      for (int n = 0; n < 4; ++n)
        for (int l = 0; l < 4; ++l)
          EXPECT_LT(std::abs(a(n, l) - t(n, l)), 1e-7 * (1 + std::abs(a(n, l))))
              << "a_" << n + 1 << "^(" << l + 1 << ") at k = " << k << ", angle " << ang
              << ": from Pi " << a(n, l) << " vs Table I " << t(n, l);
    }
  }
}

TEST(TheoryModes, EquationsSixToEightMatchFirstOrderVectors) {
  const Coefficients c = generic(0.02);
  const double kx = 0.1, ky = -0.23;
  EXPECT_LT(max_abs(eigenvectors_6_to_8(c, kx, ky) - first_order_eigenvectors(c, kx, ky)), 1e-8);
}

TEST(TheoryModes, ModeSpectraNormsAtSmallEps) {  // E_2 -> 1, E_3 = E_4 -> 1/2
  const Coefficients c = generic(1e-7);
  for (double ang : {0.2, 0.9, 2.0}) {
    const auto E = mode_spectra(c, 0.3 * std::cos(ang), 0.3 * std::sin(ang));
    EXPECT_NEAR(E[1], 1.0, 1e-5);
    EXPECT_NEAR(E[2], 0.5, 1e-5);
    EXPECT_NEAR(E[3], E[2], 1e-12);
    EXPECT_LT(E[0], 1e-10);
  }
}

// E_1 = eps^2 [(f2^(1))^2 + 2 (g3^(1))^2] (THEORY.md section 5): the quadrupole, maxima on the
// axes, zeros on the diagonals, ~ (k_y^2 - k_x^2)^2 / k^6 at small k.
TEST(TheoryModes, ModeOneHasTheQuadrupole) {
  const Coefficients c = generic(1e-3);
  const double k = 0.01;
  const double on_axis = mode_spectra(c, k, 0)[0];
  EXPECT_NEAR(mode_spectra(c, 0, k)[0] / on_axis, 1.0, 1e-6);
  EXPECT_LT(mode_spectra(c, k / std::sqrt(2.0), k / std::sqrt(2.0))[0] / on_axis, 1e-5);
  for (double ang : {0.1, 0.3, 0.6, 1.0, 1.4}) {
    const double shape = std::pow(std::cos(2 * ang), 2);
    EXPECT_NEAR(mode_spectra(c, k * std::cos(ang), k * std::sin(ang))[0] / on_axis, shape, 1e-4)
        << ang;
  }
  EXPECT_NEAR(mode_spectra(c, k / 2, 0)[0] / on_axis, 4.0, 1e-3);  // ~ 1 / k^2
  const Mat4 t = table_one(c, k, 0);
  EXPECT_NEAR(on_axis, c.eps * c.eps * (std::norm(t(1, 0)) + 2 * std::pow(t(2, 0).imag(), 2)),
              1e-9 * on_axis);
}

TEST(TheoryModes, RelaxationTimes) {
  const Coefficients c = generic();
  const auto tau = relaxation_times(small_k_eigenvalues(c, 0.1, 0));
  EXPECT_NEAR(tau[1], c.phi0 / (c.eta0 * 0.01), 1e-9);
  EXPECT_EQ(tau[2], tau[3]);
  EXPECT_GT(tau[0], tau[1]);  // R < 1 here: mode 1 is the slowest
  (void)kPi;
}

}  // namespace
}  // namespace sheardem::theory
