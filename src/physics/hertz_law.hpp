// Hertz-Mindlin contact with Tsuji damping (deck: contact.law = "hertz"; its parameters and the
// stiffness mapping: physics/hertz_parameters.hpp). The disks are taken as spheres in contact in
// the plane, as LAMMPS's 2d granular styles do (pair_style granular `hertz/material` with
// `tangential mindlin` and `damping tsuji`; pair gran/hertz/history is the same form with a
// linear dashpot): with the contact radius a = sqrt(R_eff xi), R_eff = r_i r_j / (r_i + r_j),
//   normal      F_n = k_hertz a xi - eta_n v_n,   eta_n = c_T sqrt(a)  (= alpha sqrt(2 m_eff k_hertz a),
//               Tsuji: a restitution independent of the impact velocity)
//   tangential  Mindlin's no-slip stiffness k_t = kt_over_kn k_hertz a (k_t = 8 G* a: kt_over_kn =
//               6 G* / E* = 3 (1 - nu) / (2 - nu) of one material, 1 at nu = 1/2), eta_t =
//               etat_over_etan eta_n, the spring and Coulomb rule of physics/contact_law.hpp
//               (SpringDashpot) with these coefficients of the step
//   energies    (2/5) k_hertz a xi^2 (the integral of F_n) and k_t |s|^2 / 2.
// The tangential spring's energy changes with a at a fixed s (Mindlin's stiffness grows with the
// contact); that change is neither the work of a force nor a dissipation, and it is what the
// energy budget's residual of a frictional Hertz run holds besides the integrator's error
// (LAMMPS's `mindlin_rescale` removes it by scaling s with a; the springs here keep no a).
// The contract of physics/contact_law.hpp holds: the coefficients are values of the overlap, +0
// when separated (xi clamped at 0 before the roots), the rest is SpringDashpot's selects.
#pragma once
#include "physics/contact_law.hpp"

namespace sheardem {

struct HertzLaw {
  double k_hertz = 0;  // F_n = k_hertz a xi
  double damping = 0;  // eta_n = damping sqrt(a)
  double kt_over_kn = 0, etat_over_etan = 0, mu = 0;

  KOKKOS_INLINE_FUNCTION bool frictional() const {
    return (mu > 0.0) & ((kt_over_kn > 0.0) | (etat_over_etan > 0.0));
  }
  // contact at r_i + r_j, nothing beyond
  KOKKOS_INLINE_FUNCTION double reach(double ri, double rj) const { return ri + rj; }

  template <bool Tangential = true>
  KOKKOS_INLINE_FUNCTION ContactOutput evaluate(const ContactInput& in, double dt) const {
    const ContactGeometry g = contact_geometry(in);
    const double r_eff = in.ri * in.rj / (in.ri + in.rj);
    const double xi = g.xi > 0.0 ? g.xi : 0.0;
    const double a = kmath::sqrt(r_eff * xi);  // the contact radius
    const double k_n = k_hertz * a, eta_n = damping * kmath::sqrt(a);
    const SpringDashpot law{k_n, eta_n, kt_over_kn * k_n, etat_over_etan * eta_n, mu, frictional()};
    ContactOutput out = law.template evaluate<Tangential>(in, g, dt);
    out.elastic_normal = 0.4 * k_n * out.xi * out.xi;
    out.elastic_tangential = 0.5 * law.k_t * (out.sx * out.sx + out.sy * out.sy);
    return out;
  }
};

}  // namespace sheardem
