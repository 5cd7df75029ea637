#include "theory/closure.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/constants.hpp"

namespace sheardem::theory {

namespace {

const double kSqrtPi = std::sqrt(kPi);

// Luding's global EOS constants (THEORY.md 2.1, [LIT, recalled]; monodisperse nu_max).
const double kNuMax = kPi / (2.0 * std::sqrt(3.0));
constexpr double kC1 = -0.04, kC3 = 3.25, kNuC = 0.699, kM0 = 0.0111;

// P4 = 2 nu g4 (Henderson g2 with Luding's correction) and its derivative.
void p4(double nu, double& v, double& d) {
  const double q = 1.0 - nu;
  const double g2 = (1.0 - 7.0 * nu / 16.0) / (q * q);
  const double g2p = (25.0 / 16.0 - 7.0 * nu / 16.0) / (q * q * q);
  const double corr = nu * nu * nu / (128.0 * q * q * q * q);
  const double corrp = nu * nu * (3.0 + nu) / (128.0 * q * q * q * q * q);
  const double g4 = g2 - corr, g4p = g2p - corrp;
  v = 2.0 * nu * g4;
  d = 2.0 * g4 + 2.0 * nu * g4p;
}

// P_dense = [2 nu_max / x] h(x) - 1, x = nu_max - nu, h = 1 + c1 x + c3 x^3.
void p_dense(double nu, double& v, double& d) {
  const double x = kNuMax - nu;
  const double h = 1.0 + kC1 * x + kC3 * x * x * x;
  v = 2.0 * kNuMax * h / x - 1.0;
  d = 2.0 * kNuMax * (1.0 - 2.0 * kC3 * x * x * x) / (x * x);
}

// Kinetic functions of phi, each f(phi, theta) = H(phi) theta^(power): value and dH/dphi.
struct Shape {
  double H = 0, dH = 0;
};

Shape eta_shape(const ClosureSpec& c, double phi, double G, double Gp) {
  if (c.kinetic == Kinetic::garzo_dufty) {  // THEORY.md 3.2, a2 = 0
    const double a = c.e_n;
    const double c1 = 0.25 * (1 + a) * (1 - 3 * a);
    const double N = phi / G - c1 * phi, dN = (G - phi * Gp) / (G * G) - c1;
    const double den = (1 + a) * (5 - a);
    const double sk = 8 * N / den, dsk = 8 * dN / den;
    const double F = sk * (1 + 0.5 * (1 + a) * G) + (4 / kPi) * (1 + a) * phi * G;
    const double dF = dsk * (1 + 0.5 * (1 + a) * G) + sk * 0.5 * (1 + a) * Gp +
                      (4 / kPi) * (1 + a) * (G + phi * Gp);
    return {kSqrtPi / 8 * F, kSqrtPi / 8 * dF};
  }
  // Jenkins-Richman (THEORY.md 3.1): (sqrt(pi)/8) phi [1/G + 2 + (1 + 8/pi) G]
  const double b = 1 + 8 / kPi;
  const double F = 1 / G + 2 + b * G;
  const double dF = -Gp / (G * G) + b * Gp;
  return {kSqrtPi / 8 * phi * F, kSqrtPi / 8 * (F + phi * dF)};
}

Shape kappa_shape(const ClosureSpec& c, double phi, double G, double Gp) {
  if (c.kinetic == Kinetic::garzo_dufty) {
    const double a = c.e_n;
    const double c2 = 0.375 * (1 + a) * (1 + a) * (2 * a - 1);
    // kappa*_k = 8 [1 + c2 G] / [g (1+a)(3+a)], g = G / phi
    const double N = phi * (1 + c2 * G) / G;
    const double dN = (1 + c2 * G) / G + phi * (c2 * Gp * G - (1 + c2 * G) * Gp) / (G * G);
    const double den = (1 + a) * (3 + a);
    const double sk = 8 * N / den, dsk = 8 * dN / den;
    const double F = sk * (1 + 0.75 * (1 + a) * G) + (2 / kPi) * (1 + a) * phi * G;
    const double dF = dsk * (1 + 0.75 * (1 + a) * G) + sk * 0.75 * (1 + a) * Gp +
                      (2 / kPi) * (1 + a) * (G + phi * Gp);
    return {kSqrtPi / 2 * F, kSqrtPi / 2 * dF};
  }
  const double b = 9.0 / 4.0 + 4 / kPi;
  const double F = 1 / G + 3 + b * G;
  const double dF = -Gp / (G * G) + b * Gp;
  return {kSqrtPi / 2 * phi * F, kSqrtPi / 2 * (F + phi * dF)};
}

// xi and chi: identical in both kinetic forms.
Shape xi_shape(const ClosureSpec& c, double phi, double G, double Gp) {
  const double f = (1 + c.e_n) / kSqrtPi;
  return {f * phi * G, f * (G + phi * Gp)};
}
Shape chi_shape(const ClosureSpec& c, double phi, double G, double Gp) {
  const double f = 4 / kSqrtPi * (1 - c.e_n * c.e_n);
  return {f * phi * G, f * (G + phi * Gp)};
}

Value power_law(const Shape& s, double theta, double power) {
  const double t = std::pow(theta, power);
  return {s.H * t, s.dH * t, theta > 0 ? power * s.H * t / theta : 0.0};
}

void check_range(const ClosureSpec& c, double phi) {
  if (!(phi > c.phi_c && phi < c.phi_inf))
    throw std::runtime_error("theory: phi0 = " + std::to_string(phi) +
                             " is outside the model's range phi_c = " + std::to_string(c.phi_c) +
                             " < phi < phi_inf = " + std::to_string(c.phi_inf) +
                             " (p_con is defined only there)");
}

}  // namespace

double pair_G(double phi) {
  double a, ap, b, bp;
  p4(phi, a, ap);
  p_dense(phi, b, bp);
  const double m = 1.0 / (1.0 + std::exp(-(phi - kNuC) / kM0));
  return 0.5 * (a + m * (b - a));
}

double pair_G_prime(double phi) {
  double a, ap, b, bp;
  p4(phi, a, ap);
  p_dense(phi, b, bp);
  const double m = 1.0 / (1.0 + std::exp(-(phi - kNuC) / kM0));
  const double mp = m * (1 - m) / kM0;
  return 0.5 * (ap + mp * (b - a) + m * (bp - ap));
}

double p_con(const ClosureSpec& c, double phi) {
  return c.a0_over_kn * c.k_n * std::log((c.phi_inf - c.phi_c) / (c.phi_inf - phi));
}
double p_con_phi(const ClosureSpec& c, double phi) {
  return c.a0_over_kn * c.k_n / (c.phi_inf - phi);
}

Pointwise evaluate(const ClosureSpec& c, double phi, double theta, double eps) {
  if (c.kinetic == Kinetic::given)
    throw std::logic_error("theory: evaluate() needs a kinetic closure, not 'given'");
  const double G = pair_G(phi), Gp = pair_G_prime(phi);
  Pointwise w;
  // p_kin = [1 + (1+e_n) G] phi theta; p_phi, p_theta as in THEORY.md section 2.
  w.p.v = (1 + (1 + c.e_n) * G) * phi * theta + p_con(c, phi);
  w.p.phi = theta * (1 + (1 + c.e_n) * (G + phi * Gp)) + p_con_phi(c, phi);
  w.p.theta = phi * (1 + (1 + c.e_n) * G);
  w.eta = power_law(eta_shape(c, phi, G, Gp), theta, 0.5);
  w.xi = power_law(xi_shape(c, phi, G, Gp), theta, 0.5);
  w.kappa = power_law(kappa_shape(c, phi, G, Gp), theta, 0.5);
  w.chi = power_law(chi_shape(c, phi, G, Gp), theta, 1.5);
  if (c.contact == Contact::frictional) {
    // Option B: eta_con = mu_c p_con / eps, chi_con = eps^2 eta_con (THEORY.md section 4).
    if (!(eps > 0)) throw std::runtime_error("theory: contact = \"frictional\" needs eps > 0");
    w.eta.v += c.mu_c * p_con(c, phi) / eps;
    w.eta.phi += c.mu_c * p_con_phi(c, phi) / eps;
    w.chi.v += eps * c.mu_c * p_con(c, phi);
    w.chi.phi += eps * c.mu_c * p_con_phi(c, phi);
  }
  return w;
}

double homogeneous_theta(const ClosureSpec& c, double phi0, double eps) {
  check_range(c, phi0);
  if (!(eps > 0))
    throw std::runtime_error("theory: eps^2 eta = chi has no positive solution at eps = " +
                             std::to_string(eps) + " (an unsheared state cools to theta = 0)");
  // Kinetic parts: eta = eta_hat sqrt(theta), chi = chi_hat theta^(3/2), so theta0 =
  // eps^2 eta_hat / chi_hat. Option B's contact parts cancel exactly (chi_con = eps^2 eta_con).
  const double G = pair_G(phi0), Gp = pair_G_prime(phi0);
  const double eta_hat = eta_shape(c, phi0, G, Gp).H;
  const double chi_hat = chi_shape(c, phi0, G, Gp).H;
  if (!(eta_hat > 0) || !(chi_hat > 0))
    throw std::runtime_error("theory: eps^2 eta = chi has no solution at phi0 = " +
                             std::to_string(phi0) + ": eta_kin / sqrt(theta) = " +
                             std::to_string(eta_hat) + ", chi_kin / theta^1.5 = " +
                             std::to_string(chi_hat) + " (both must be > 0; e_n < 1 needed)");
  return eps * eps * eta_hat / chi_hat;
}

Coefficients homogeneous_coefficients(const ClosureSpec& c, double phi0, double eps, double theta0) {
  check_range(c, phi0);
  Coefficients k;
  k.phi0 = phi0;
  k.eps = eps;
  k.theta0 = theta0 > 0 ? theta0 : homogeneous_theta(c, phi0, eps);
  const Pointwise w = evaluate(c, phi0, k.theta0, eps);
  k.p0 = w.p.v, k.p_phi = w.p.phi, k.p_theta = w.p.theta;
  k.eta0 = w.eta.v, k.eta_phi = w.eta.phi, k.eta_theta = w.eta.theta;
  k.xi0 = w.xi.v, k.kappa0 = w.kappa.v;
  k.chi0 = w.chi.v, k.chi_phi = w.chi.phi, k.chi_theta = w.chi.theta;
  k.omega_phi = eps * eps * k.eta_phi - k.chi_phi;        // (B9)
  k.omega_theta = eps * eps * k.eta_theta - k.chi_theta;  // (B9)
  return k;
}

double Coefficients::J() const { return std::sqrt(p0 * p_theta + phi0 * phi0 * p_phi); }
double Coefficients::A() const {
  const double j = J();
  return (eta0 + xi0 + kappa0 * p0 * p_theta / (j * j)) / (2 * phi0);
}
double Coefficients::R() const {
  const double j = J();
  return phi0 * phi0 * kappa0 * p_phi / (eta0 * j * j);
}

Kinetic kinetic_from_name(const std::string& name) {
  if (name == "jenkins_richman") return Kinetic::jenkins_richman;
  if (name == "garzo_dufty") return Kinetic::garzo_dufty;
  if (name == "given") return Kinetic::given;
  throw std::invalid_argument("theory: unknown closure '" + name + "'");
}
Contact contact_from_name(const std::string& name) {
  if (name == "none") return Contact::none;
  if (name == "frictional") return Contact::frictional;
  throw std::invalid_argument("theory: unknown contact closure '" + name + "'");
}
const char* name_of(Kinetic k) {
  switch (k) {
    case Kinetic::jenkins_richman: return "jenkins_richman";
    case Kinetic::garzo_dufty: return "garzo_dufty";
    case Kinetic::given: return "given";
  }
  return "?";
}
const char* name_of(Contact c) { return c == Contact::none ? "none" : "frictional"; }

}  // namespace sheardem::theory
