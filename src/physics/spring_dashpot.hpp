// The linear spring-dashpot contact's parameters (docs/deck.md, [contact] and [run]): restitution
// <-> stiffness and damping, and the stability bound on the time step. Plain host functions, no
// Kokkos, so the deck parser (built alone by the fuzzer) derives with the simulator's formulas.
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>

#include "core/constants.hpp"

namespace sheardem {

// Linear spring-dashpot between two disks of mass m = 1 (reduced mass 1/2): the damped
// oscillator gives e_n = exp(-pi / sqrt(2 k_n / eta_n^2 - 1)), and t_m = eta_n / k_n. With
// a = (pi / ln e_n)^2 + 1 = 2 k_n / eta_n^2: k_n = 2 / (a t_m^2), eta_n = k_n t_m.
// Returns {k_n, eta_n}.
inline std::pair<double, double> stiffness_from_restitution(double e_n, double t_m) {
  const double q = kPi / std::log(e_n);
  const double a = q * q + 1.0;
  const double k_n = 2.0 / (a * t_m * t_m);
  return {k_n, k_n * t_m};
}

// Underdamped (the contact rebounds): 2 k_n / eta_n^2 > 1, i.e. eta_n < sqrt(2 k_n).
inline double damping_ratio(double k_n, double eta_n) { return 2.0 * k_n / (eta_n * eta_n); }

// The inverse; 0 for a critically or over-damped contact (2 k_n / eta_n^2 <= 1: no rebound).
inline double restitution_from_stiffness(double k_n, double eta_n) {
  const double ratio = damping_ratio(k_n, eta_n);
  if (!(ratio > 1.0)) return 0.0;
  return std::exp(-kPi / std::sqrt(ratio - 1.0));
}

// The stability bound on dt (docs/deck.md, dt_max). The integrator (kernels/integrate.hpp,
// stages/simulation.hpp step) is velocity Verlet whose forces at t + dt see the half-step
// velocity c(t + dt/2): for one mode x'' + c x' + w^2 x = 0 the step is the leapfrog
//   v' = (1 - dt c) v - dt w^2 x,  x' = x + dt v',
// with det = 1 - dt c and trace = 2 - dt^2 w^2 - dt c; both roots lie in the unit circle iff
//   dt^2 w^2 + 2 dt c < 4,  i.e.  dt < 2 (sqrt(1 + zeta^2) - zeta) / w = 4 / (c + sqrt(c^2 + 4 w^2)),
// zeta = c / (2 w). The second form also holds for a pure dashpot (w = 0: dt < 2 / c).
inline double damped_mode_dt(double w2, double c) { return 4.0 / (c + std::sqrt(c * c + 4.0 * w2)); }

// A disk has at most this many contacts at once (the Gershgorin factor below).
constexpr double kMaxContactsPerDisk = 6.0;

// One contact between two disks of unit mass (every species has m = 1): its stiffness and its
// damping per unit mass are k and eta times the inverse effective mass of the contact's motion,
//   normal      1/m_i + 1/m_j = 2,
//   tangential  1/m_i + 1/m_j + R_i^2/I_i + R_j^2/I_j = 2 + 4 = 6 with spins (I = m d^2 / 8 at
//               the contact radius R = d / 2, so R^2 / I = 2 / m whatever the diameter: the
//               small species is no stiffer than the large), 2 without.
// The tangential mode exists only for a frictional law (mu > 0 and k_t or eta_t > 0, as
// HookeLaw::frictional). With z contacts per disk the largest eigenvalue of M^-1 K (and of
// M^-1 C) is at most z times the one contact's (Gershgorin on the contact-space matrix B B^T: a
// contact's diagonal a, <= 2 (z - 1) neighbours sharing a disk, each coupling <= a / 2), so the
// packing's bound is the one-contact bound of z k and z eta (z = `contacts`; 1: one contact).
// Returns the smaller of the normal and the tangential bound (each mode on its own: the normal
// and tangential parts of a contact are orthogonal).
inline double stability_dt(double k_n, double eta_n, double k_t, double eta_t, double mu, bool rotation,
                           double contacts = kMaxContactsPerDisk) {
  const double normal = damped_mode_dt(contacts * 2.0 * k_n, contacts * 2.0 * eta_n);
  const bool frictional = mu > 0 && (k_t > 0 || eta_t > 0);
  if (!frictional) return normal;
  const double inv_mass_t = rotation ? 6.0 : 2.0;
  const double tangential = damped_mode_dt(contacts * inv_mass_t * k_t, contacts * inv_mass_t * eta_t);
  return std::min(normal, tangential);
}

}  // namespace sheardem
