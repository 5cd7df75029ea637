// Exact hydrodynamic modes (issue 12): the continuity equation on every exact eigenvector (and how
// far the paper's vectors are from it), first order on the exact L0 basis against the exact
// eigenvectors of L0 + eps L1 (O(eps^2)), and the paper E1's sign change on k_exceptional.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "theory/exact_modes.hpp"

namespace sheardem::theory {
namespace {

constexpr double kPi = 3.14159265358979323846;

// inputs/theory_fig3.toml: JR + option B, mu_c = 0.3, phi0 = 0.84, k_n for e_n = 0.7.
Coefficients fig3(double eps) {
  ClosureSpec s;
  s.contact = Contact::frictional;
  return homogeneous_coefficients(s, 0.84, eps);
}

TEST(TheoryExact, ContinuityEquationHoldsForEveryExactEigenvector) {
  const Coefficients c = fig3(2.5e-5);
  const double dk = 2 * kPi / 354.9;
  const int n = 16;
  for (Operator op : {Operator::full, Operator::L0L1, Operator::L0}) {
    SCOPED_TRACE(name_of(op));
    const auto modes = grid_modes(op, c, dk, n);
    double worst = 0;
    for (std::size_t at = 0; at < modes.size(); ++at) {
      const double kx = dk * (static_cast<double>(at % (2 * n + 1)) - n);
      const double ky = dk * (static_cast<double>(at / (2 * n + 1)) - n);
      if (kx == 0 && ky == 0) continue;
      for (int l = 0; l < 4; ++l)
        worst = std::max(worst, continuity_residual(c, kx, ky, modes[at].lambda[l], modes[at].right.col(l)));
    }
    EXPECT_LT(worst, 1e-9);  // measured 1.2e-11 (the paper construction: O(1))
  }
  // The paper's first-order vectors with the small-k lambda0: how far they are from it.
  double paper = 0;
  for (double k : {dk, 0.1, 0.5})
    for (double t : {0.0, kPi / 4}) {
      const double kx = k * std::cos(t), ky = k * std::sin(t);
      const Mat4 P = first_order_eigenvectors(c, kx, ky);
      const auto lam = small_k_eigenvalues(c, kx, ky);
      for (int l = 0; l < 4; ++l) paper = std::max(paper, continuity_residual(c, kx, ky, lam[l], P.col(l)));
    }
  std::cout << "paper construction: max |lambda dphi - phi0 k.u| / scale = " << paper << "\n";
  RecordProperty("paper_continuity_residual", std::to_string(paper));
  EXPECT_GT(paper, 1e-3);  // the paper's mode-1 vector breaks mass conservation (THEORY.md 9)
}

TEST(TheoryExact, FirstOrderOnExactL0ConvergesAsEpsSquared) {
  // Coefficients held fixed; only the eps multiplying L1 shrinks. k = 0.02 < k* = 0.053.
  Coefficients c = fig3(2.5e-5);
  const double k = 0.02, t = 0.3, kx = k * std::cos(t), ky = k * std::sin(t);
  const LabelledModes l0 = modes_by_paper_basis(Operator::L0, c, kx, ky);
  double previous = 0;
  for (int j = 0; j < 5; ++j) {
    c.eps = 2.5e-6 / std::pow(2.0, j);
    const FirstOrder f = first_order_exact_L0(c, kx, ky, l0, /*with_advection=*/false);
    const LabelledModes ex = continue_modes(Operator::L0L1, c, l0, kx, ky, kx, ky, 1);
    double err = 0;
    for (int l = 0; l < 4; ++l)
      err = std::max(err, (f.modes.right.col(l) - ex.right.col(l)).norm() / ex.right.col(l).norm());
    if (j > 0) {
      const double order = std::log2(previous / err);
      SCOPED_TRACE("eps = " + std::to_string(c.eps * 1e6) + "e-6, error = " + std::to_string(err));
      EXPECT_NEAR(order, 2.0, 0.1);
    }
    previous = err;
  }
}

TEST(TheoryExact, PaperE1SignChangeLandsOnKExceptional) {
  for (double eps : {2.5e-5, 2.5e-4}) {
    const Coefficients c = fig3(eps);
    const double ks = k_exceptional_closed_form(c);
    SCOPED_TRACE("eps = " + std::to_string(eps) + ", k* = " + std::to_string(ks));
    // Within 1 % of the numerical exceptional point of L0.
    EXPECT_NEAR(k_exceptional_numerical(c, 100 * ks) / ks, 1.0, 0.01);
    // E1(axis) - E1(diagonal) of the paper construction changes sign at k*.
    auto quad = [&](double k) {
      return mode_spectra(c, k, 0)[0] - mode_spectra(c, k / std::sqrt(2.0), k / std::sqrt(2.0))[0];
    };
    double lo = 0.3 * ks, hi = 3 * ks;
    ASSERT_GT(quad(lo), 0);  // axis lobes below k*
    ASSERT_LT(quad(hi), 0);  // diagonal lobes beyond
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (quad(mid) > 0 ? lo : hi) = mid;
    }
    EXPECT_NEAR(0.5 * (lo + hi) / ks, 1.0, 0.01);
  }
}

}  // namespace
}  // namespace sheardem::theory
