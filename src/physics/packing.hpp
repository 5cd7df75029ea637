// The bidisperse packing of [system] (docs/deck.md): N/2 small and N/2 large disks whose mean
// diameter d_m = (d_small + d_large) / 2 = 1 is the length unit, in a square periodic box.
// Plain host functions, no Kokkos (the deck parser uses them).
#pragma once
#include <cmath>
#include <cstdint>

#include "core/constants.hpp"

namespace sheardem {

struct Diameters {
  double small = 0, large = 0;
};

// d_small = 2 / (1 + ratio), d_large = ratio * d_small: their mean is 1.
inline Diameters bidisperse_diameters(double diameter_ratio) {
  const double small = 2.0 / (1.0 + diameter_ratio);
  return {small, diameter_ratio * small};
}

// L = sqrt(sum(pi d_i^2 / 4) / phi) for N/2 disks of each diameter.
inline double square_box_length(std::int64_t n_particles, const Diameters& d, double phi) {
  const double half = static_cast<double>(n_particles / 2);
  const double disk_area = half * kPi / 4.0 * (d.small * d.small + d.large * d.large);
  return std::sqrt(disk_area / phi);
}

}  // namespace sheardem
