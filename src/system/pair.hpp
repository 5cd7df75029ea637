// The pair test: the separation r_i - r_j of two disks by the box's minimum image (Lees-Edwards,
// Box::minimum_image) and the distance r_i + r_j at which they touch. The one spelling of it for
// every kernel that visits pairs.
#pragma once
#include "system/box.hpp"

namespace sheardem {

struct PairSeparation {
  double dx, dy;  // r_i - r_j, minimum image
  KOKKOS_INLINE_FUNCTION double r2() const { return dx * dx + dy * dy; }
  // strictly closer than `reach` (a contact distance, plus a skin or a margin)
  KOKKOS_INLINE_FUNCTION bool within(double reach) const { return r2() < reach * reach; }
};

// r_i - r_j of disks at (xi, yi) and (xj, yj): swapping i and j gives exactly the negated vector.
KOKKOS_INLINE_FUNCTION PairSeparation pair_separation(const Box& b, double xi, double yi, double xj, double yj) {
  PairSeparation s{xi - xj, yi - yj};
  b.minimum_image(s.dx, s.dy);
  return s;
}

// r_i + r_j of disks of diameters di, dj: where the contact law's overlap starts
// (physics/contact_law.hpp). 0.5 (di + dj) is bitwise 0.5 di + 0.5 dj (halving is exact above the
// subnormals), so a kernel that adds radii gets the same bits.
KOKKOS_INLINE_FUNCTION double contact_distance(double di, double dj) { return 0.5 * (di + dj); }

}  // namespace sheardem
