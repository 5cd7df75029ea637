// The spectrum's k grid from a largest wavenumber, one rule for the deck's [spectrum] k_max and
// `sheardem spectrum --k-max`. In core, below both the deck and the spectrum stage (no Kokkos: the
// deck parser includes it); the names stay the spectrum's (sheardem::spectrum).
#pragma once
#include <algorithm>
#include <cmath>

#include "core/constants.hpp"

namespace sheardem::spectrum {

constexpr int kMaxGrid = 4096;  // points per axis the deck accepts

// Grid points per axis that hold |k_x|, |k_y| <= k_max in a box of side L: 2 ceil(k_max L / (2 pi)),
// at least 4. A k_max within 1e-12 (relative) above a lattice wavenumber 2 pi m / L counts as that
// wavenumber, so k_max = 2 pi m / L gives 2 m whichever way its rounding went. A double, so a
// caller can reject a grid beyond any int (compare it with kMaxGrid before converting); NaN stays NaN.
inline double grid_for_k_max(double k_max, double L) {
  constexpr double kSlack = 1e-12;
  return std::max(2.0 * std::ceil(k_max * L / (2.0 * kPi) * (1 - kSlack)), 4.0);
}

}  // namespace sheardem::spectrum
