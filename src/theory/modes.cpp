#include "theory/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sheardem::theory {

namespace {

const cplx I(0.0, 1.0);
const double kSqrt2 = std::sqrt(2.0);

// Scaled quantities of (B13): x_bar = x / phi0.
struct Bars {
  double p0, p_phi, p_theta, eta0, eta_phi, eta_theta, xi0, kappa0, omega_phi, omega_theta;
  explicit Bars(const Coefficients& c)
      : p0(c.p0 / c.phi0), p_phi(c.p_phi / c.phi0), p_theta(c.p_theta / c.phi0),
        eta0(c.eta0 / c.phi0), eta_phi(c.eta_phi / c.phi0), eta_theta(c.eta_theta / c.phi0),
        xi0(c.xi0 / c.phi0), kappa0(c.kappa0 / c.phi0), omega_phi(c.omega_phi / c.phi0),
        omega_theta(c.omega_theta / c.phi0) {}
};

}  // namespace

Mat4 hydro_matrix(const Coefficients& c, double kx, double ky) {  // (B19)
  const Bars b(c);
  const double e = c.eps, k2 = kx * kx + ky * ky;
  Mat4 L;
  L << 0, 0, c.phi0 * kx, c.phi0 * ky,
      b.omega_phi, b.omega_theta - b.kappa0 * k2, b.p0 * kx - 2 * e * b.eta0 * ky,
      b.p0 * ky - 2 * e * b.eta0 * kx,
      e * b.eta_phi * ky - b.p_phi * kx, e * b.eta_theta * ky - b.p_theta * kx,
      -(b.eta0 * k2 + b.xi0 * kx * kx), -b.xi0 * kx * ky - e,
      e * b.eta_phi * kx - b.p_phi * ky, e * b.eta_theta * kx - b.p_theta * ky, -b.xi0 * kx * ky,
      -(b.eta0 * k2 + b.xi0 * ky * ky);
  return L;
}

Mat4 L0_matrix(const Coefficients& c, double kx, double ky) {  // (B27)
  const Bars b(c);
  const double k2 = kx * kx + ky * ky;
  Mat4 L;
  L << 0, 0, c.phi0 * kx, c.phi0 * ky,
      0, -b.kappa0 * k2, b.p0 * kx, b.p0 * ky,
      -b.p_phi * kx, -b.p_theta * kx, -(b.eta0 * k2 + b.xi0 * kx * kx), -b.xi0 * kx * ky,
      -b.p_phi * ky, -b.p_theta * ky, -b.xi0 * kx * ky, -(b.eta0 * k2 + b.xi0 * ky * ky);
  return L;
}

Mat4 L1_matrix(const Coefficients& c, double kx, double ky) {  // (B28)
  const Bars b(c);
  Mat4 L;
  L << 0, 0, 0, 0,
      0, 0, -2 * b.eta0 * ky, -2 * b.eta0 * kx,
      b.eta_phi * ky, b.eta_theta * ky, 0, -1,
      b.eta_phi * kx, b.eta_theta * kx, 0, 0;
  return L;
}

Mat4 L2_matrix(const Coefficients& c) {  // (B29): omega_bar = eps^2 Omega_bar
  const Bars b(c);
  const double e2 = c.eps * c.eps;
  Mat4 L = Mat4::Zero();
  if (e2 > 0) {
    L(1, 0) = b.omega_phi / e2;
    L(1, 1) = b.omega_theta / e2;
  }
  return L;
}

std::array<cplx, 4> small_k_eigenvalues(const Coefficients& c, double kx, double ky) {
  const double k2 = kx * kx + ky * ky, k = std::sqrt(k2), J = c.J();
  const double re34 = -c.A() * k2;
  return {cplx(-c.phi0 * c.kappa0 * c.p_phi / (J * J) * k2, 0),  // (C32)
          cplx(-c.eta0 / c.phi0 * k2, 0),                         // (C33)
          cplx(re34, J / c.phi0 * k),                             // (C34)
          cplx(re34, -J / c.phi0 * k)};                           // (C35)
}

Mat4 psi0(const Coefficients& c, double kx, double ky) {  // (D4)
  const double k = std::hypot(kx, ky), hx = kx / k, hy = ky / k, J = c.J();
  const double s = kSqrt2 * J, f2 = c.phi0 * c.phi0;
  Mat4 P;
  P << c.p_theta / J, 0, f2 / s, f2 / s,
      -c.p_phi / J, 0, c.p0 / s, c.p0 / s,
      0, hy, I * hx / kSqrt2, -I * hx / kSqrt2,
      0, -hx, I * hy / kSqrt2, -I * hy / kSqrt2;
  return P;
}

Mat4 psi0_inv(const Coefficients& c, double kx, double ky) {  // (D6)
  const double k = std::hypot(kx, ky), hx = kx / k, hy = ky / k, J = c.J();
  const double s = kSqrt2 * J;
  Mat4 P;
  P << c.p0 / J, -c.phi0 * c.phi0 / J, 0, 0,
      0, 0, hy, -hx,
      c.p_phi / s, c.p_theta / s, -I * hx / kSqrt2, -I * hy / kSqrt2,
      c.p_phi / s, c.p_theta / s, I * hx / kSqrt2, I * hy / kSqrt2;
  return P;
}

NumericalModes numerical_L0_modes(const Coefficients& c, double kx, double ky) {
  Eigen::ComplexEigenSolver<Mat4> solver(L0_matrix(c, kx, ky));
  const auto ref = small_k_eigenvalues(c, kx, ky);
  std::array<int, 4> perm{0, 1, 2, 3}, best = perm;
  double best_cost = std::numeric_limits<double>::infinity();
  do {
    double cost = 0;
    for (int l = 0; l < 4; ++l) cost += std::abs(solver.eigenvalues()(perm[l]) - ref[l]);
    if (cost < best_cost) best_cost = cost, best = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  NumericalModes m;
  for (int l = 0; l < 4; ++l) {
    m.lambda[l] = solver.eigenvalues()(best[l]);
    m.right.col(l) = solver.eigenvectors().col(best[l]).normalized();
  }
  return m;
}

std::array<double, 4> relaxation_times(const std::array<cplx, 4>& lambda) {
  std::array<double, 4> tau{};
  for (int l = 0; l < 4; ++l) tau[l] = -1.0 / lambda[l].real();
  return tau;
}

Mat4 pi_numerical(const Coefficients& c, double kx, double ky, double h_rel) {  // (D7)
  const double h = h_rel * std::hypot(kx, ky);
  const Mat4 dpsi = (psi0(c, kx, ky + h) - psi0(c, kx, ky - h)) / (2 * h);
  return psi0_inv(c, kx, ky) * (L1_matrix(c, kx, ky) * psi0(c, kx, ky) + kx * dpsi);
}

Mat4 pi_closed_form(const Coefficients& c, double kx, double ky) {  // (D8)-(D12)
  const Bars b(c);
  const double k2 = kx * kx + ky * ky, k = std::sqrt(k2), J = c.J(), f2 = c.phi0 * c.phi0;
  const double a = (c.p_theta * b.eta_phi - c.p_phi * b.eta_theta) / J;               // (D9)
  const double bb = (f2 * b.eta_phi + c.p0 * b.eta_theta) / (kSqrt2 * J);             // (D10)
  const double cp = (f2 * b.eta_phi + c.p0 * b.eta_theta + 2 * c.p_theta * b.eta0) / J;  // (D11)
  const double cm = (f2 * b.eta_phi + c.p0 * b.eta_theta - 2 * c.p_theta * b.eta0) / J;  // (D12)
  const double d = (ky * ky - kx * kx) / k, xy = kx * ky / k, xy2 = kx * ky / k2;
  const double hx2 = kx * kx / k2, q = kSqrt2 * c.p_theta * b.eta0 / J;
  const double r1 = 2 * f2 * b.eta0 / J;
  Mat4 P;
  P << 0, r1 * d, I * kSqrt2 * r1 * xy, -I * kSqrt2 * r1 * xy,
      a * d, xy2, bb * d - I / kSqrt2, bb * d + I / kSqrt2,
      -kSqrt2 * I * a * xy, -q * d - kSqrt2 * I * hx2, -xy2 / 2 - I * cp * xy, xy2 / 2 - I * cm * xy,
      kSqrt2 * I * a * xy, -q * d + kSqrt2 * I * hx2, xy2 / 2 + I * cm * xy, -xy2 / 2 + I * cp * xy;
  return P;
}

Mat4 a_coefficients(const Mat4& pi, const std::array<cplx, 4>& lambda0) {  // (B36)
  Mat4 a = Mat4::Zero();
  for (int n = 0; n < 4; ++n)
    for (int l = 0; l < 4; ++l)
      if (n != l) a(n, l) = pi(n, l) / (lambda0[l] - lambda0[n]);
  return a;
}

Mat4 table_one(const Coefficients& c, double kx, double ky) {
  const double k2 = kx * kx + ky * ky, k = std::sqrt(k2), J = c.J(), A = c.A();
  const double f = c.phi0, f2 = f * f;
  const double D1 = c.eta0 * J * J - f2 * c.kappa0 * c.p_phi;
  const double Q = f * c.kappa0 * c.p_phi - A * J * J;
  const double Dq = f2 * Q * Q * k2 + std::pow(J, 6);
  const double B = c.eta0 - f * A, Db = B * B * k2 + J * J;
  const double S = c.p_theta * c.eta_phi - c.p_phi * c.eta_theta;
  const double T = f2 * c.eta_phi + c.p0 * c.eta_theta;
  const double yx = ky * ky - kx * kx, xy = kx * ky;
  const double f1_2 = -2 * f2 * c.eta0 * J / D1 * yx / (k2 * k);
  const double f1_3 = 2 * kSqrt2 * f2 * c.eta0 * std::pow(J, 4) / Dq * xy / k2;
  const double g1_3 = 2 * kSqrt2 * f2 * f * c.eta0 * J * Q / Dq * xy / k;
  const double f2_1 = J * S / D1 * yx / (k2 * k);
  // Table I prints "- J^2" in f2^(3) and an extra phi0 in the denominator of g2^(3); (B36)
  // with D8 gives "- phi0 J^2" and no phi0 there (docs/theory.md, Table I).
  const double f2_3 = (B * T * yx - f * J * J) / (kSqrt2 * J * Db * k);
  const double g2_3 = (-T * yx - f * B * k2) / (kSqrt2 * Db * k2);
  const double f3_1 = kSqrt2 * std::pow(J, 4) * S / Dq * xy / k2;
  const double g3_1 = kSqrt2 * f * J * S * Q / Dq * xy / k;
  const double f3_2 = kSqrt2 * (f * J * J * kx * kx + c.p_theta * c.eta0 * B * yx * k2) /
                      (Db * J * k2 * k);
  const double g3_2 = kSqrt2 * (-c.p_theta * c.eta0 * yx + f * B * kx * kx) / (Db * k2);
  const double f4_3 = (T - 2 * c.p_theta * c.eta0) / (2 * J * J) * xy / k2;
  const double g4_3 = -f / (4 * J) * xy / (k2 * k);
  Mat4 a = Mat4::Zero();
  a(1, 0) = f2_1;
  a(2, 0) = cplx(f3_1, g3_1), a(3, 0) = std::conj(a(2, 0));
  a(0, 1) = f1_2;
  a(2, 1) = cplx(f3_2, g3_2), a(3, 1) = std::conj(a(2, 1));
  a(0, 2) = cplx(f1_3, g1_3), a(0, 3) = std::conj(a(0, 2));
  a(1, 2) = cplx(f2_3, g2_3), a(1, 3) = std::conj(a(1, 2));
  a(3, 2) = cplx(f4_3, g4_3), a(2, 3) = std::conj(a(3, 2));
  return a;
}

Mat4 first_order_eigenvectors(const Coefficients& c, double kx, double ky, double h_rel) {
  const Mat4 P0 = psi0(c, kx, ky);
  const Mat4 a = a_coefficients(pi_numerical(c, kx, ky, h_rel), small_k_eigenvalues(c, kx, ky));
  return P0 + c.eps * P0 * a;  // (B25), (B34)
}

Mat4 eigenvectors_6_to_8(const Coefficients& c, double kx, double ky) {
  const Mat4 t = table_one(c, kx, ky);
  const double k = std::hypot(kx, ky), hx = kx / k, hy = ky / k, J = c.J(), e = c.eps;
  const double f2 = c.phi0 * c.phi0, s2 = kSqrt2;
  const double f2_1 = t(1, 0).real(), f3_1 = t(2, 0).real(), g3_1 = t(2, 0).imag();
  const double f1_2 = t(0, 1).real(), f3_2 = t(2, 1).real(), g3_2 = t(2, 1).imag();
  const double f1_3 = t(0, 2).real(), g1_3 = t(0, 2).imag(), f2_3 = t(1, 2).real(),
               g2_3 = t(1, 2).imag(), f4_3 = t(3, 2).real(), g4_3 = t(3, 2).imag();
  Mat4 P;
  P.col(0) << c.p_theta / J + e * s2 * f2 / J * f3_1, -c.p_phi / J + e * s2 * c.p0 / J * f3_1,
      e * (hy * f2_1 - s2 * hx * g3_1), -e * (hx * f2_1 + s2 * hy * g3_1);  // (6)
  P.col(1) << e * (c.p_theta / J * f1_2 + s2 * f2 / J * f3_2),
      e * (-c.p_phi / J * f1_2 + s2 * c.p0 / J * f3_2), hy - e * s2 * hx * g3_2,
      -hx - e * s2 * hy * g3_2;  // (7)
  const double sJ = s2 * J;
  P.col(2) << f2 / sJ + e * (f2 * f4_3 + s2 * c.p_theta * f1_3) / sJ +
                  I * e * (f2 * g4_3 + s2 * c.p_theta * g1_3) / sJ,
      c.p0 / sJ + e * (c.p0 * f4_3 - s2 * c.p_phi * f1_3) / sJ +
          I * e * (c.p0 * g4_3 - s2 * c.p_phi * g1_3) / sJ,
      I * hx / s2 + e * (hx * g4_3 + s2 * hy * f2_3) / s2 + I * e * (s2 * hy * g2_3 - hx * f4_3) / s2,
      I * hy / s2 + e * (hy * g4_3 - s2 * hx * f2_3) / s2 -
          I * e * (s2 * hx * g2_3 + hy * f4_3) / s2;  // (8)
  P.col(3) = P.col(2).conjugate();
  return P;
}

std::array<double, 4> mode_spectra(const Coefficients& c, double kx, double ky, double h_rel) {
  const Mat4 P = first_order_eigenvectors(c, kx, ky, h_rel);
  std::array<double, 4> E{};
  for (int l = 0; l < 4; ++l) E[l] = std::norm(P(2, l)) + std::norm(P(3, l));
  return E;
}

}  // namespace sheardem::theory
