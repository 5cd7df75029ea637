// Closures of the continuum model of Sec. III (paper) and THEORY.md sections 2-4: pressure
// p = p_kin + p_con, the pair-correlation function G(phi) (Luding's global fit, dense branch),
// kinetic eta, xi, kappa, chi for disks (Jenkins-Richman default, Garzo-Dufty alternative),
// contact parts (option A: none; option B: frictional eta_con = mu_c p_con / eps), and a
// "given coefficients" mode. Units: m = 1, d_m = 1, t_m = eta_n / k_n; theta per unit mass.
#pragma once
#include <string>

namespace sheardem::theory {

enum class Kinetic { jenkins_richman, garzo_dufty, given };
enum class Contact { none, frictional };  // option A, option B (THEORY.md section 4)

struct ClosureSpec {
  Kinetic kinetic = Kinetic::jenkins_richman;
  Contact contact = Contact::none;
  double e_n = 0.7;           // normal restitution
  double k_n = 0.025451;      // normal stiffness in m / t_m^2 (THEORY.md section 1)
  double a0_over_kn = 3.25e-2;// a0 = 3.25e-2 k_n (paper, Sec. III)
  double phi_inf = 0.9;       // closest packing of p_con
  double phi_c = 0.8;         // critical area fraction (p_con = 0 there)
  double mu_c = 0.3;          // macroscopic friction of option B
};

// Luding's global fit, dense branch with the merging function (THEORY.md 2.1).
double pair_G(double phi);         // G(phi) = phi g(phi)
double pair_G_prime(double phi);   // dG/dphi, closed form

// Contact pressure p_con = a0 ln[(phi_inf - phi_c)/(phi_inf - phi)] and d p_con / d phi.
double p_con(const ClosureSpec& c, double phi);
double p_con_phi(const ClosureSpec& c, double phi);

// Values and first derivatives of one function f(phi, theta).
struct Value {
  double v = 0, phi = 0, theta = 0;
};

// Everything L(k) needs at the homogeneous state (B4-B9), unscaled (no bars).
struct Coefficients {
  double phi0 = 0, theta0 = 0, eps = 0;
  double p0 = 0, p_phi = 0, p_theta = 0;
  double eta0 = 0, eta_phi = 0, eta_theta = 0;
  double xi0 = 0, kappa0 = 0;
  double chi0 = 0, chi_phi = 0, chi_theta = 0;
  double omega_phi = 0, omega_theta = 0;  // (B9): eps^2 eta_alpha - chi_alpha
  double J() const;                       // sqrt(p0 p_theta + phi0^2 p_phi) (C9)
  double A() const;                       // (eta0 + xi0 + kappa0 p0 p_theta / J^2) / (2 phi0), Table I
  double R() const;                       // phi0^2 kappa0 p_phi / (eta0 J^2): mode 1 slowest iff R < 1
};

// The pointwise closure at any (phi, theta): pressure, eta, xi, kappa, chi with derivatives.
struct Pointwise {
  Value p, eta, xi, kappa, chi;
};
Pointwise evaluate(const ClosureSpec& c, double phi, double theta, double eps);

// Homogeneous temperature from eps^2 eta = chi (Appendix B1). Throws std::runtime_error with a
// clear message when phi0 is outside phi_c < phi < phi_inf or the balance has no solution.
double homogeneous_theta(const ClosureSpec& c, double phi0, double eps);

// Coefficients at (phi0, theta0); theta0 <= 0 means "solve the balance".
Coefficients homogeneous_coefficients(const ClosureSpec& c, double phi0, double eps,
                                      double theta0 = 0);

// Parse names used by the deck: "jenkins_richman" | "garzo_dufty" | "given", "none" | "frictional".
Kinetic kinetic_from_name(const std::string& name);
Contact contact_from_name(const std::string& name);
const char* name_of(Kinetic k);
const char* name_of(Contact c);

}  // namespace sheardem::theory
