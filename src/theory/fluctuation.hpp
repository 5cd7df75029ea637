// The steady spectrum of linearised fluctuating hydrodynamics (issue 12, docs/theory.md,
// "Fluctuation spectrum"):
//     d psi / dt = (L + eps k_x d/dk_y) psi + noise,   <noise_k(t) noise_k(t')^H> = N(k) delta(t - t')
// solved along sheared wave vectors k(t) = (k_x, k_y0 - eps k_x t), on which d psi/dt = L(k(t)) psi
// + noise. The steady covariance at the lab point k is
//     C(k) = int_0^inf Phi(s) N(k(-s)) Phi(s)^H ds,   k(-s) = (k_x, k_y + eps k_x s),
// Phi(s) the propagator from -s to 0. C is per unit area: the FDT noise gives C_uu = theta0 /
// phi0 in the velocity block alone (equipartition), and E(k) = (m n0 / 2) <|du_k|^2> =
// (phi0 / 2) L^2 (C_ux,ux + C_uy,uy) (mass density phi0 in the paper's units) maps it onto the
// spectrum stage's normalisation, E = L^2 theta0 for equipartition (docs/spectrum.md).
#pragma once
#include <string>

#include "theory/modes.hpp"

namespace sheardem::theory {

// Noise models (the momentum noise is the divergence of a random stress s: conserved).
//   fdt:          <s s> = 2 theta0 (viscosity tensor: eta0, xi0) and heat-flux noise
//                 <q q> = 2 theta0^2 kappa0: N_uu = (2 theta0/phi0)(eta_bar0 k^2 + xi_bar0 k k),
//                 N_thth = (2 theta0^2/phi0) kappa_bar0 k^2 (Landau-Lifshitz at theta0).
//   shear_stress: a random s_xy = s_yx only, <s_xy s_xy> = 2 a theta0 eta0 (a =
//                 noise_shear_amplitude): N_uu = (2 a theta0 eta_bar0/phi0) [[k_y^2, k_x k_y],
//                 [k_x k_y, k_x^2]].
//   fdt+shear_stress: the sum.
enum class Noise { fdt, shear_stress, fdt_shear_stress };
Noise noise_from_name(const std::string& name);  // "fdt" | "shear_stress" | "fdt+shear_stress"
const char* name_of(Noise n);
const char* description_of(Noise n);

struct NoiseSpec {
  Noise model = Noise::fdt;
  double shear_amplitude = 1.0;
};
Mat4 noise_covariance(const NoiseSpec& noise, const Coefficients& c, double kx, double ky);

struct SteadyCovariance {
  Mat4 C = Mat4::Zero();
  int steps = 0;
  bool converged = false;  // false: a mode that never decays (C is then NaN)
};

// Integration knobs: each step moves k_y by `k_step` |k| (and lasts at most 1 / min|Re lambda|),
// two half steps with L at the step's ends (second order); stops when the remaining
// contribution Phi X Phi^H (X: the steady covariance at the current k) is below `tol` of C on
// every diagonal entry.
struct SolverSpec {
  double k_step = 0.05;
  double tol = 1e-10;
  int max_steps = 20000;
  // The operator: the full L of (B19) (omega block in), or L0 + eps L1 without it (the omega
  // block is O(eps), not O(eps^2), when theta0 ~ eps^2: THEORY.md 9; the theory band of fig3).
  bool omega_block = true;
};

// The steady covariance at the lab point (kx, ky) under the full L of (B19) (or L0 + eps L1).
SteadyCovariance steady_covariance(const Coefficients& c, const NoiseSpec& noise, double kx,
                                   double ky, const SolverSpec& solver = {});

// E(k) = (phi0 / 2) L^2 (C_22 + C_33).
double fluctuation_E(const Coefficients& c, const Mat4& C, double box_length);

}  // namespace sheardem::theory
