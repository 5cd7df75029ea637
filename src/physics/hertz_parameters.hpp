// The Hertz-Mindlin contact's parameters (docs/deck.md, [contact] with law = "hertz"; the law itself:
// physics/hertz_law.hpp): the stiffness mapping from the deck's k_n, Tsuji's damping factor of the
// restitution, and the stability bound on the time step. Plain host functions, no Kokkos (the deck
// parser is built alone by the fuzzer).
#pragma once
#include <cmath>

#include "physics/spring_dashpot.hpp"

namespace sheardem {

// Every disk has m = 1: a pair's reduced mass is 1/2.
constexpr double kReducedMass = 0.5;
// R_eff = r_i r_j / (r_i + r_j) of two disks of the mean diameter d_m = 1: the stiffness mapping's.
constexpr double kMeanReducedRadius = 0.25;
// The largest overlap, in d_small, at which dt_max takes the Hertz stiffness: the watchdog's bound
// (stages/watchdog.hpp stops a run past it), so the bound holds for every state a run may reach.
constexpr double kLargestOverlap = 1.0;

// The time unit and the stiffness: t_m and k_n are the deck's, as for the linear law (from e_n and
// t_m, or given). The Hertz spring F_n = k_hertz a xi (a = sqrt(R_eff xi), the contact radius) of
// two mean disks has the secant stiffness F_n / xi = k_n at the reference overlap xi_ref
// (contact.hertz_overlap): k_hertz = k_n / sqrt(R_m xi_ref). Near xi_ref the two laws have the
// same stiffness, so the paper's time unit, dt and overlaps carry over.
inline double hertz_constant(double k_n, double xi_ref) { return k_n / std::sqrt(kMeanReducedRadius * xi_ref); }

// Tsuji, Tanaka and Ishida, Powder Technol. 71, 239 (1992): the dashpot eta_n = alpha sqrt(2 m_eff
// k_n(xi)) of a Hertz spring of secant stiffness k_n(xi) = k_hertz a gives a restitution that does
// not depend on the impact velocity (the equation of motion m_eff xi'' = -K xi^(3/2) - alpha
// sqrt(2 m_eff K) xi^(1/4) xi' has no velocity scale). alpha(e) is the polynomial fit of LAMMPS's
// pair_style granular `damping tsuji` (whose current version has the same factor sqrt(2): the
// mass in Tsuji's sqrt(m k) is the disk's, 2 m_eff). A fine integration of that equation gives back
// e to within 1.1e-3 for 0.1 <= e < 1 (1e-2 at e = 0.01; tests/physics/test_hertz_collision.cpp).
inline double tsuji_alpha(double e) {
  const double e2 = e * e, e3 = e2 * e;
  return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * e2 * e2 - 18.022 * e2 * e3 +
         4.8218 * e3 * e3;
}
// The law's damping coefficient: eta_n = tsuji_damping sqrt(a) = alpha sqrt(2 m_eff k_hertz a).
inline double tsuji_damping(double alpha, double k_hertz) { return alpha * std::sqrt(2.0 * kReducedMass * k_hertz); }

// The stability bound on dt (docs/deck.md): the linear law's (stability_dt, spring_dashpot.hpp) of
// the stiffest contact a run may hold: two large disks (R_eff = d_large / 4) at the overlap
// kLargestOverlap d_small, with the normal spring's tangent stiffness dF_n / dxi = 1.5 k_hertz a,
// its dashpot, and the Mindlin spring k_t = kt_over_kn k_hertz a (and its dashpot) at that a. Every
// coefficient grows with the overlap, so a smaller overlap is stable at this dt too.
inline double hertz_stability_dt(double k_hertz, double damping, double kt_over_kn, double etat_over_etan, double mu,
                                 bool rotation, double d_small, double d_large) {
  const double a = std::sqrt(0.25 * d_large * kLargestOverlap * d_small);
  const double eta_n = damping * std::sqrt(a);
  return stability_dt(1.5 * k_hertz * a, eta_n, kt_over_kn * k_hertz * a, etat_over_etan * eta_n, mu, rotation);
}

}  // namespace sheardem
