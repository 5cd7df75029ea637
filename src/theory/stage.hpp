// The theory stage as the CLI runs it: deck -> closure -> coefficients -> eigenvalues, tau_l,
// E_l maps -> one HDF5 file (layout in docs/theory.md).
#pragma once
#include <cstdint>
#include <string>

#include "deck/params.hpp"
#include "theory/closure.hpp"

namespace sheardem::theory {

double fitted_mu_c(const std::string& timeseries_path);  // steady sigma_xy / p of a run
ClosureSpec closure_spec(const Params& p);  // kinetic, contact, e_n, k_n, a0, phi_inf, phi_c, mu_c
// The homogeneous-state coefficients the deck asks for; throws std::runtime_error (with the
// reason) when the balance has no solution.
Coefficients coefficients(const Params& p);

struct StageSummary {
  Coefficients coef;
  bool mode1_slowest = false;  // tau_1 > tau_2, tau_3 at every k of the relaxation line
  std::string path;
  double k_exceptional = 0, k_exceptional_numerical = 0;  // /validity
  std::int64_t fluctuation_unconverged = 0;
};

// Computes everything and writes <output.dir>/<theory.file> atomically.
StageSummary run_theory_stage(const Params& p);

}  // namespace sheardem::theory
