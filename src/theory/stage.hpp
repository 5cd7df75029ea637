// The theory stage as the CLI runs it: deck -> closure -> coefficients -> eigenvalues, tau_l,
// E_l maps -> one HDF5 file (layout in docs/theory.md).
#pragma once
#include <cstdint>
#include <string>

#include "deck/params.hpp"
#include "theory/closure.hpp"

namespace sheardem::theory {

// mu_c of option B and where it came from. From a run (`mu_c_from`, a run folder or its
// timeseries.h5): the steady sigma_xy / p, the run summary's estimator (src/core/steady_state.hpp:
// mean of the `friction` column over the second half of the run in strain, SE of 10 block means),
// shifted by `mu_c_shift_se` SE. Throws std::invalid_argument "theory.mu_c_from = "...": why".
struct MuC {
  double value = 0;             // what the closure uses
  double mean = 0, se = 0;      // the run's steady friction (se = 0 for a deck value)
  double shift_se = 0;          // value = mean + shift_se * se
  double strain_lo = 0, strain_hi = 0;
  std::int64_t rows = 0;        // time-series rows in the window
  std::string source;           // "deck" or the timeseries.h5 read
};
MuC fitted_mu_c(const std::string& from, double shift_se = 0);
MuC mu_c_of(const TheoryParams& t);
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
  MuC mu_c;
};

// Computes everything and writes <output.dir>/<theory.file> atomically.
StageSummary run_theory_stage(const Params& p);

}  // namespace sheardem::theory
