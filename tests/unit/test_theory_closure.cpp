// Theory stage, closures: THEORY.md section 5 reference values, closed-form derivatives against
// finite differences, the homogeneous balance and its errors, the R diagnostic.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "deck/deck.hpp"
#include "theory/closure.hpp"

namespace sheardem::theory {
namespace {

ClosureSpec paper_spec(Kinetic kin = Kinetic::jenkins_richman, Contact con = Contact::none) {
  ClosureSpec c;
  c.kinetic = kin;
  c.contact = con;
  c.e_n = 0.7;
  c.k_n = stiffness_from_restitution(0.7, 1.0).first;  // 0.025451 (THEORY.md section 1)
  return c;
}

void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

TEST(TheoryClosure, PairCorrelationTable) {  // THEORY.md section 2.1 table
  const double phi[] = {0.80, 0.82, 0.84, 0.86, 0.88};
  const double G[] = {7.9814, 9.9222, 13.0330, 18.8072, 33.1800};
  const double Gp[] = {78.70, 119.58, 202.24, 412.03, 1253.2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(pair_G(phi[i]), G[i], 6e-5) << phi[i];
    expect_rel(pair_G_prime(phi[i]), Gp[i], 1e-4, "G'");
    const double h = 1e-6;
    expect_rel(pair_G_prime(phi[i]), (pair_G(phi[i] + h) - pair_G(phi[i] - h)) / (2 * h), 1e-7,
               "G' vs finite difference");
  }
  // below the transition the g4 branch is used: finite and positive, derivative consistent
  for (double p : {0.3, 0.6, 0.7}) {
    EXPECT_GT(pair_G(p), 0);
    expect_rel(pair_G_prime(p), (pair_G(p + 1e-6) - pair_G(p - 1e-6)) / 2e-6, 1e-6, "G' low");
  }
}

TEST(TheoryClosure, ReferenceValuesAtPhi084) {  // THEORY.md section 5 (closure A, JR)
  const ClosureSpec s = paper_spec();
  const double eps = 2.5e-5;
  EXPECT_NEAR(s.k_n, 0.025451, 1e-6);
  expect_rel(p_con(s, 0.84), 4.2254e-4, 2e-4, "p_con");
  expect_rel(p_con_phi(s, 0.84), 1.37862e-2, 1e-5, "p_con_phi");
  expect_rel(homogeneous_theta(s, 0.84, eps) / (eps * eps), 0.71337, 1e-4, "theta0 / eps^2");
  const Coefficients c = homogeneous_coefficients(s, 0.84, eps);
  expect_rel(c.theta0, 4.459e-10, 2e-4, "theta0");
  expect_rel(c.p_theta, 19.4512, 1e-5, "p_theta");
  expect_rel(c.p0, 4.2255e-4, 2e-4, "p0");
  expect_rel(c.p_phi, 1.37864e-2, 1e-5, "p_phi");
  expect_rel(c.J(), 0.133965, 1e-5, "J");
  expect_rel(c.eta0, 1.898e-4, 1e-3, "eta0");
  expect_rel(c.kappa0, 7.70e-4, 2e-3, "kappa0");
  // the balance itself (B9 at the homogeneous state)
  expect_rel(eps * eps * c.eta0, c.chi0, 1e-12, "eps^2 eta0 = chi0");
}

TEST(TheoryClosure, KineticTableOfThreeTwo) {  // THEORY.md 3.2 table, in units of sqrt(theta)
  const double th = 1.0;
  const auto jr = evaluate(paper_spec(Kinetic::jenkins_richman), 0.84, th, 1e-3);
  const auto gd = evaluate(paper_spec(Kinetic::garzo_dufty), 0.84, th, 1e-3);
  expect_rel(jr.eta.v, 8.99, 1e-3, "eta JR");
  expect_rel(gd.eta.v, 6.59, 1e-3, "eta GD");
  expect_rel(jr.kappa.v, 36.5, 2e-3, "kappa JR");
  expect_rel(gd.kappa.v, 19.0, 2e-3, "kappa GD");
  EXPECT_DOUBLE_EQ(jr.xi.v, gd.xi.v);
  EXPECT_DOUBLE_EQ(jr.chi.v, gd.chi.v);
  // GD at e_n = 1 is JR (THEORY.md 3.2: the alpha -> 1 limit)
  ClosureSpec e1 = paper_spec(Kinetic::garzo_dufty), j1 = paper_spec();
  e1.e_n = j1.e_n = 1.0;
  const auto a = evaluate(e1, 0.83, 2.0, 1e-3), b = evaluate(j1, 0.83, 2.0, 1e-3);
  expect_rel(a.eta.v, b.eta.v, 1e-13, "GD -> JR eta");
  expect_rel(a.kappa.v, b.kappa.v, 1e-13, "GD -> JR kappa");
  expect_rel(a.eta.phi, b.eta.phi, 1e-12, "GD -> JR eta_phi");
  expect_rel(a.kappa.phi, b.kappa.phi, 1e-12, "GD -> JR kappa_phi");
}

void check_derivatives(const ClosureSpec& s, double phi, double th, double eps) {
  const auto w = evaluate(s, phi, th, eps);
  const double hp = 1e-6, ht = 1e-6 * th;
  const auto pp = evaluate(s, phi + hp, th, eps), pm = evaluate(s, phi - hp, th, eps);
  const auto tp = evaluate(s, phi, th + ht, eps), tm = evaluate(s, phi, th - ht, eps);
  const auto check = [&](const Value& v, const Value& a, const Value& b, const Value& c,
                         const Value& d, const char* name) {
    expect_rel(v.phi, (a.v - b.v) / (2 * hp), 1e-6, name);
    EXPECT_NEAR(v.theta, (c.v - d.v) / (2 * ht), 1e-6 * std::abs(v.theta) + 1e-12) << name;
  };
  check(w.p, pp.p, pm.p, tp.p, tm.p, "p");
  check(w.eta, pp.eta, pm.eta, tp.eta, tm.eta, "eta");
  check(w.xi, pp.xi, pm.xi, tp.xi, tm.xi, "xi");
  check(w.kappa, pp.kappa, pm.kappa, tp.kappa, tm.kappa, "kappa");
  check(w.chi, pp.chi, pm.chi, tp.chi, tm.chi, "chi");
}

TEST(TheoryClosure, DerivativesMatchFiniteDifferences) {
  for (Kinetic kin : {Kinetic::jenkins_richman, Kinetic::garzo_dufty})
    for (Contact con : {Contact::none, Contact::frictional})
      for (double phi : {0.81, 0.84, 0.87}) {
        SCOPED_TRACE(std::string(name_of(kin)) + " " + name_of(con) + " phi " + std::to_string(phi));
        check_derivatives(paper_spec(kin, con), phi, 0.37, 1e-2);
      }
}

TEST(TheoryClosure, BalanceErrors) {
  const ClosureSpec s = paper_spec();
  EXPECT_THROW(homogeneous_theta(s, 0.79, 1e-4), std::runtime_error);
  EXPECT_THROW(homogeneous_theta(s, 0.9, 1e-4), std::runtime_error);
  EXPECT_THROW(homogeneous_theta(s, 0.84, 0), std::runtime_error);
  ClosureSpec elastic = s;
  elastic.e_n = 1.0;  // no dissipation: no steady state
  try {
    homogeneous_theta(elastic, 0.84, 1e-4);
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no solution"), std::string::npos) << e.what();
  }
}

TEST(TheoryClosure, OptionBKeepsTheBalanceAndShrinksR) {
  const double eps = 2.5e-5;
  const auto a = homogeneous_coefficients(paper_spec(), 0.84, eps);
  const auto b = homogeneous_coefficients(paper_spec(Kinetic::jenkins_richman, Contact::frictional),
                                          0.84, eps);
  EXPECT_DOUBLE_EQ(a.theta0, b.theta0);
  expect_rel(b.eta0 - a.eta0, 0.3 * p_con(paper_spec(), 0.84) / eps, 1e-12, "eta_con");
  expect_rel(b.omega_phi, a.omega_phi, 1e-9, "omega_phi unchanged");
  // THEORY.md section 4 table: A (JR) 2.20, A (GD) 1.56, B (mu_c = 0.3) ~ 1e-4
  EXPECT_NEAR(a.R(), 2.20, 0.01);
  EXPECT_NEAR(homogeneous_coefficients(paper_spec(Kinetic::garzo_dufty), 0.84, eps).R(), 1.56, 0.01);
  EXPECT_GT(b.R(), 0.3e-4);
  EXPECT_LT(b.R(), 3e-4);
}

}  // namespace
}  // namespace sheardem::theory
