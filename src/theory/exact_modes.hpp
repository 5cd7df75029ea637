// Exact hydrodynamic modes (issue 12): eigenvectors of the full L(k) of (B19), of L0 + eps L1 and
// of L0, in the paper's gauge, with labels carried continuously over the lab k-grid; first order
// in eps on the exact L0 eigenbasis; and the validity numbers of the paper's construction
// (k_exceptional, P). docs/theory.md, "Constructions".
//
// Paper gauge: a vector v is labelled mode l and scaled so that its l-th coordinate in the basis
// of (D4) is 1, (Psi0^-1(k) v)_l = 1, the normalisation psi^(l) = psi0^(l) + eps sum_{n != l}
// a_n^(l) psi0^(n) of (B34) uses. E_l = |du_x|^2 + |du_y|^2 of that vector.
#pragma once
#include <array>
#include <functional>
#include <vector>

#include "theory/modes.hpp"

namespace sheardem::theory {

enum class Operator { full, L0L1, L0 };  // L of (B19) (omega block in), L0 + eps L1, L0 (B27)
Mat4 operator_matrix(Operator op, const Coefficients& c, double kx, double ky);
const char* name_of(Operator op);

// One k: eigenvalues and right eigenvectors (columns) in the paper gauge, labelled l = 0..3.
struct LabelledModes {
  std::array<cplx, 4> lambda{};
  Mat4 right = Mat4::Zero();
  std::array<double, 4> E() const;  // |du_x|^2 + |du_y|^2 of each column
};

// The paper-gauge scaling of column l: v / (Psi0^-1 v)_l.
Vec4 to_paper_gauge(const Coefficients& c, double kx, double ky, const Vec4& v, int l);

// Labels at a point from the paper basis alone: the permutation that puts each eigenvector on
// the psi0^(l) that dominates its coordinates (used where a continuation starts).
LabelledModes modes_by_paper_basis(Operator op, const Coefficients& c, double kx, double ky);
// Labels carried from `from` (at k_from) to k along the straight segment in `substeps` steps,
// each step matching eigenvectors by their overlap in the paper coordinates.
LabelledModes continue_modes(Operator op, const Coefficients& c, const LabelledModes& from,
                             double kx_from, double ky_from, double kx, double ky, int substeps);

// The lab grid k = dk (n_x, n_y), |n_x|, |n_y| <= n: labels carried ring by ring (Chebyshev
// ring r from its parent (n_x - sgn n_x, n_y - sgn n_y) on ring r - 1); ring 1 is reached from
// k = 1e-2 dk along its own direction, labelled by the paper basis there. Row-major over
// (n_y, n_x), like /spectra; the k = 0 entry is left zero.
std::vector<LabelledModes> grid_modes(Operator op, const Coefficients& c, double dk, int n,
                                      int substeps = 4);

// First order in eps on the exact L0 eigenbasis Phi0 (paper gauge): psi^(l) = phi0^(l) + eps
// sum_{n != l} a_n^(l) phi0^(n), a_n^(l) = Pi_nl / (lambda0^(l) - lambda0^(n)), Pi = Phi0^-1
// (L1 Phi0 + k_x dPhi0/dk_y) (B36, D7 with Phi0 for Psi0); `with_advection` = false drops the
// k_x d/dk_y term (then the exact partner is L0 + eps L1 at fixed k). Each psi^(l) is rescaled
// back to the paper gauge. `a` returns eps a_n^(l).
struct FirstOrder {
  LabelledModes modes;  // lambda = lambda0 + eps Pi_ll
  Mat4 eps_a = Mat4::Zero();
};
FirstOrder first_order_exact_L0(const Coefficients& c, double kx, double ky,
                                const LabelledModes& l0, bool with_advection = true,
                                double h_rel = 1e-5);

// Row 1 of L: lambda dphi = phi0 k.u for every eigenvector of L, L0 + eps L1 and L0. Returns
// |lambda v_phi - phi0 k.u| / (|lambda v_phi| + phi0 |k| |u|): 0 up to rounding for an exact
// eigenvector.
double continuity_residual(const Coefficients& c, double kx, double ky, cplx lambda, const Vec4& v);

// Validity of the paper's construction (THEORY.md 9).
// k*^2 = J^2 / [(phi0 A - phi0^2 kappa0 p_phi / J^2)(eta0 - phi0 A)]: where the sound pair of
// L0 turns overdamped (closed form); NaN if the bracket is not positive.
double k_exceptional_closed_form(const Coefficients& c);
// The same point from L0 itself: the smallest k (along k_x, L0 is isotropic) at which L0 has
// no complex pair; bisection after a scan up to k_max. NaN if none below k_max.
double k_exceptional_numerical(const Coefficients& c, double k_max);
// P = p_theta eta_phi - p_phi eta_theta: the axis lobes of the consistent constructions ~ P^2.
double P_coefficient(const Coefficients& c);

}  // namespace sheardem::theory
