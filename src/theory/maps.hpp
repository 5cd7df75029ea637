// The lab-grid maps of issue 12 beside the paper's /spectra: exact modes of L and of
// L0 + eps L1, first order on the exact L0 basis, the fluctuation spectrum and the validity flags.
// Row-major (k_y rows, k_x columns) over k = dk (n_x, n_y), |n_x|, |n_y| <= n, NaN at k = 0.
#pragma once
#include <array>
#include <vector>

#include "theory/exact_modes.hpp"
#include "theory/fluctuation.hpp"

namespace sheardem::theory {

struct ModeMaps {
  std::array<std::vector<double>, 4> E, lambda_re, lambda_im;
  double max_continuity_residual = 0;  // over modes and grid
};

struct ValidityMaps {
  double k_exceptional = 0, k_exceptional_numerical = 0, P = 0;
  double max_eps_a = 0;           // paper construction: max |eps a_n^(l)|
  double max_eps_a_exact_L0 = 0;  // first order on the exact L0 basis
  double max_continuity_paper = 0;  // paper vectors' |lambda dphi - phi0 k.u| / scale, lambda0
  std::vector<double> eps_a_paper, growing, growing_L0L1, merge12, merge12_L0L1;
};

struct FluctuationMaps {
  std::vector<double> E;
  std::vector<double> steps;
  std::int64_t unconverged = 0;
};

struct TheoryMaps {
  ModeMaps exact, exact_L0L1, first_order_exact_L0;
  ValidityMaps validity;
  FluctuationMaps fluctuation;
};

// solver.omega_block = false puts L0 + eps L1 in place of the full L in `exact` (then equal to
// `exact_L0L1`) and in the fluctuation spectrum; validity and the other maps do not change.
TheoryMaps theory_maps(const Coefficients& c, double dk, int n, double h_rel, const NoiseSpec& noise,
                       const SolverSpec& solver, double box_length);

}  // namespace sheardem::theory
