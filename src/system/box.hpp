// The L x L periodic box sheared by Lees-Edwards boundaries. The image of a particle at (x, y)
// across the top boundary sits at (x + offset, y + L) and moves faster by rate * L along x.
#pragma once
#include <cmath>

#include "core/kokkos_compat.hpp"

namespace sheardem {

struct Box {
  double L = 1.0;
  double offset = 0.0;  // Lees-Edwards offset, kept in [0, L) (double, valid for any strain)
  double rate = 0.0;    // gammadot

  // Minimum-image separation r_i - r_j; dy crosses the y boundary with the LE shift of x.
  // Written so that swapping i and j gives exactly the negated vector (springs stay antisymmetric).
  // No branch (a loop over pairs vectorizes): the image shift is a select, the same bits as
  // dy -= L, dx -= offset (and the mirror case).
  KOKKOS_INLINE_FUNCTION void minimum_image(double& dx, double& dy) const {
    const double shift = dy > 0.5 * L ? -1.0 : (dy < -0.5 * L ? 1.0 : 0.0);
    dy = shift != 0.0 ? dy + shift * L : dy;
    dx = shift != 0.0 ? dx + shift * offset : dx;
    dx -= L * nearest_integer(dx * (1.0 / L));  // 1/L: hoisted out of the callers' loops
  }

  // Round half away from zero by truncation: antisymmetric (n(-a) = -n(a)) and inline on every
  // target (floor/rint are library calls on baseline x86-64).
  KOKKOS_INLINE_FUNCTION static double nearest_integer(double a) {
    return double(static_cast<long long>(a + (a >= 0.0 ? 0.5 : -0.5)));
  }

  // Wrap a position into [0, L)^2. Crossing y changes x by the offset; the peculiar velocity is
  // unchanged (the image moves with the mean flow of its own height).
  KOKKOS_INLINE_FUNCTION void wrap(double& x, double& y) const {
    if (y >= L) {
      y -= L;
      x -= offset;
    } else if (y < 0.0) {
      y += L;
      x += offset;
    }
    if (y >= L || y < 0.0) {  // a jump of more than L per step: only reachable by a broken run
      const double n = kmath::floor(y / L);
      y -= n * L;
      x -= n * offset;
      if (y >= L) y -= L;
    }
    x -= L * kmath::floor(x / L);
    if (x >= L) x -= L;  // x slightly below 0 rounds to L
  }

  // Advance the offset by one strain increment, modulo L.
  void advance(double dgamma) {
    offset += dgamma * L;
    offset = std::fmod(offset, L);
    if (offset < 0.0) offset += L;
  }
};

}  // namespace sheardem
