#include "theory/maps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "theory/parallel.hpp"

namespace sheardem::theory {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void init(ModeMaps& m, std::size_t size) {
  for (int l = 0; l < 4; ++l) {
    m.E[l].assign(size, kNaN);
    m.lambda_re[l].assign(size, kNaN);
    m.lambda_im[l].assign(size, kNaN);
  }
}

void store(ModeMaps& m, std::size_t at, const LabelledModes& modes) {
  const auto E = modes.E();
  for (int l = 0; l < 4; ++l) {
    m.E[l][at] = E[l];
    m.lambda_re[l][at] = modes.lambda[l].real();
    m.lambda_im[l][at] = modes.lambda[l].imag();
  }
}

double max_residual(const Coefficients& c, double kx, double ky, const LabelledModes& m) {
  double r = 0;
  for (int l = 0; l < 4; ++l) r = std::max(r, continuity_residual(c, kx, ky, m.lambda[l], m.right.col(l)));
  return r;
}

bool growing(const LabelledModes& m) {
  for (const cplx& z : m.lambda)
    if (z.real() > 0) return true;
  return false;
}

// Modes 1 and 2 form a complex-conjugate pair (they have merged at an exceptional point).
bool merged12(const LabelledModes& m) {
  const cplx a = m.lambda[0], b = m.lambda[1];
  return std::abs(a.imag()) > 1e-9 * std::abs(a) && std::abs(a - std::conj(b)) < 1e-6 * std::abs(a);
}

}  // namespace

TheoryMaps theory_maps(const Coefficients& c, double dk, int n, double h_rel, const NoiseSpec& noise,
                       const SolverSpec& solver, double box_length) {
  const std::size_t side = 2 * static_cast<std::size_t>(n) + 1, size = side * side;
  const auto l0l1 = grid_modes(Operator::L0L1, c, dk, n);
  const auto full = solver.omega_block ? grid_modes(Operator::full, c, dk, n) : l0l1;
  const auto l0 = grid_modes(Operator::L0, c, dk, n);
  TheoryMaps out;
  init(out.exact, size), init(out.exact_L0L1, size), init(out.first_order_exact_L0, size);
  ValidityMaps& v = out.validity;
  for (auto* m : {&v.eps_a_paper, &v.growing, &v.growing_L0L1, &v.merge12, &v.merge12_L0L1})
    m->assign(size, kNaN);
  out.fluctuation.E.assign(size, kNaN);
  out.fluctuation.steps.assign(size, 0);
  std::vector<double> res_full(size, 0), res_l0l1(size, 0), res_paper(size, 0), a_l0(size, 0);
  std::vector<char> unconverged(size, 0);
  parallel_for(size, [&](std::size_t at) {
    const double kx = dk * (static_cast<double>(at % side) - n);
    const double ky = dk * (static_cast<double>(at / side) - n);
    if (kx == 0 && ky == 0) return;
    store(out.exact, at, full[at]);
    store(out.exact_L0L1, at, l0l1[at]);
    res_full[at] = max_residual(c, kx, ky, full[at]);
    res_l0l1[at] = max_residual(c, kx, ky, l0l1[at]);
    const FirstOrder f = first_order_exact_L0(c, kx, ky, l0[at], true, h_rel);
    store(out.first_order_exact_L0, at, f.modes);
    a_l0[at] = f.eps_a.cwiseAbs().maxCoeff();
    // The paper's construction (B36 on the small-k basis), as /spectra builds it.
    const auto lam0 = small_k_eigenvalues(c, kx, ky);
    const Mat4 a = a_coefficients(pi_numerical(c, kx, ky, h_rel), lam0);
    v.eps_a_paper[at] = c.eps * a.cwiseAbs().maxCoeff();
    const Mat4 P = first_order_eigenvectors(c, kx, ky, h_rel);
    for (int l = 0; l < 4; ++l)
      res_paper[at] = std::max(res_paper[at], continuity_residual(c, kx, ky, lam0[l], P.col(l)));
    v.growing[at] = growing(full[at]), v.growing_L0L1[at] = growing(l0l1[at]);
    v.merge12[at] = merged12(full[at]), v.merge12_L0L1[at] = merged12(l0l1[at]);
    const SteadyCovariance s = steady_covariance(c, noise, kx, ky, solver);
    out.fluctuation.E[at] = fluctuation_E(c, s.C, box_length);
    out.fluctuation.steps[at] = s.steps;
    unconverged[at] = !s.converged;
  });
  auto vmax = [](const std::vector<double>& x) {
    double m = 0;
    for (double y : x)
      if (std::isfinite(y)) m = std::max(m, y);
    return m;
  };
  out.exact.max_continuity_residual = vmax(res_full);
  out.exact_L0L1.max_continuity_residual = vmax(res_l0l1);
  v.max_continuity_paper = vmax(res_paper);
  v.max_eps_a = vmax(v.eps_a_paper);
  v.max_eps_a_exact_L0 = vmax(a_l0);
  v.k_exceptional = k_exceptional_closed_form(c);
  v.k_exceptional_numerical = k_exceptional_numerical(c, 100 * dk * n);
  v.P = P_coefficient(c);
  for (char u : unconverged) out.fluctuation.unconverged += u;
  return out;
}

}  // namespace sheardem::theory
