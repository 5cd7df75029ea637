// Hydrodynamic modes of the linearised model (paper Appendix B-D): the hydrodynamic matrix L(k)
// (B19) and its split L0 + eps L1 + eps^2 L2 (B27-B29); the small-k zeroth-order eigenvalues
// (C32-C35) and eigenvectors Psi0, Psi0^-1 (C10-C17 = D4, D6); the numerical eigen-decomposition
// of L0(k); the first-order matrix Pi (D7) numerically and in closed form (D8); the coefficients
// a_n^(l) (B36) and the functions of Table I; the eigenvectors (6)-(8) and the mode spectra
// E_l(k) = |du_k^(l)|^2. Vector order: (dphi, dtheta, du_x, du_y) (B18); mode l = 1..4 is
// index l - 1.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <complex>

#include "theory/closure.hpp"

namespace sheardem::theory {

using cplx = std::complex<double>;
using Mat4 = Eigen::Matrix4cd;
using Vec4 = Eigen::Vector4cd;

Mat4 hydro_matrix(const Coefficients& c, double kx, double ky);  // L of (B19)
Mat4 L0_matrix(const Coefficients& c, double kx, double ky);     // (B27)
Mat4 L1_matrix(const Coefficients& c, double kx, double ky);     // (B28)
Mat4 L2_matrix(const Coefficients& c);                           // (B29), Omega = omega / eps^2

// lambda0^(l) of (C32)-(C35) (leading orders in k).
std::array<cplx, 4> small_k_eigenvalues(const Coefficients& c, double kx, double ky);

Mat4 psi0(const Coefficients& c, double kx, double ky);      // (D4): columns are psi0^(l) (C36)
Mat4 psi0_inv(const Coefficients& c, double kx, double ky);  // (D6): rows are the left vectors

// Eigen-decomposition of L0(k) (Eigen's ComplexEigenSolver), modes labelled by matching to the
// small-k eigenvalues (the permutation closest to C32-C35).
struct NumericalModes {
  std::array<cplx, 4> lambda;
  Mat4 right;  // columns: right eigenvectors, unit 2-norm
};
NumericalModes numerical_L0_modes(const Coefficients& c, double kx, double ky);

// tau_l = -1 / Re lambda_l (Appendix C2).
std::array<double, 4> relaxation_times(const std::array<cplx, 4>& lambda);

// Pi = Psi0^-1 (L1 + k_x d/dk_y) Psi0 (D7); the k_y derivative by central differences, step
// h_rel * k.
Mat4 pi_numerical(const Coefficients& c, double kx, double ky, double h_rel = 1e-5);
Mat4 pi_closed_form(const Coefficients& c, double kx, double ky);  // (D8)

// a_n^(l) = Pi_nl / (lambda0^(l) - lambda0^(n)), a_l^(l) = 0 (B36); a(n, l) with n, l 0-based.
Mat4 a_coefficients(const Mat4& pi, const std::array<cplx, 4>& lambda0);

// Table I, as the complex a_n^(l) they form: a_n^(l) = f_n^(l) + I g_n^(l); entries that
// follow by conjugation (Table II caption) are filled too, the diagonal is 0.
Mat4 table_one(const Coefficients& c, double kx, double ky);

// First-order right eigenvectors psi^(l) = psi0^(l) + eps sum_n a_n^(l) psi0^(n) (B25, B34),
// from the numerical Pi and the small-k eigenvalues.
Mat4 first_order_eigenvectors(const Coefficients& c, double kx, double ky, double h_rel = 1e-5);
// Eqs. (6)-(8) written out with the Table I functions (psi^(4) = psi^(3)*).
Mat4 eigenvectors_6_to_8(const Coefficients& c, double kx, double ky);

// E_l(k) = |du_k^(l)|^2 of the first-order eigenvectors.
std::array<double, 4> mode_spectra(const Coefficients& c, double kx, double ky, double h_rel = 1e-5);

}  // namespace sheardem::theory
