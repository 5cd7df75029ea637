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

// Largest stable velocity-Verlet step for the stiffest mode. Per contact: omega_n^2 = k_n / m_eff
// = 2 k_n; tangential omega_t^2 = k_t (2 for translation + 4 for rotation of a disk with
// I = m d^2 / 8 at contact radius d/2, i.e. 6 with spins, 2 without), 0 when mu = 0 (no
// tangential spring). A disk has at most 6 contacts at once, so by Gershgorin
// omega_max^2 <= 6 max(omega_n^2, omega_t^2). For a damped oscillator the explicit scheme is
// stable for omega dt <= 2 (sqrt(1 + zeta^2) - zeta), zeta = eta_n / (2 sqrt(k_n m_eff)).
inline double stability_dt(double k_n, double eta_n, double k_t, double mu, bool rotation) {
  const double omega_n2 = 2.0 * k_n;
  const double omega_t2 = mu > 0 ? k_t * (rotation ? 6.0 : 2.0) : 0.0;
  const double omega_max = std::sqrt(6.0 * std::max(omega_n2, omega_t2));
  const double zeta = eta_n / (2.0 * std::sqrt(0.5 * k_n));
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega_max;
}

}  // namespace sheardem
