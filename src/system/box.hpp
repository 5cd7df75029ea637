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
  // unchanged (the image moves with the mean flow of its own height). No branch, so that the
  // host's drift loop vectorizes (kernels/integrate.hpp): every value is computed and the
  // conditions pick (g++ keeps a branch around a conditional operation or a short-circuit ||),
  // the same bits as y -= L, x -= offset (and the mirror case).
  KOKKOS_FORCEINLINE_FUNCTION void wrap(double& x, double& y) const {
    const bool above = y >= L, below = y < 0.0;
    const double shift = above ? -1.0 : (below ? 1.0 : 0.0);
    const double ys = y + shift * L, xs = x + shift * offset;
    y = shift != 0.0 ? ys : y;
    x = shift != 0.0 ? xs : x;
    // a jump of more than L per step (only reachable by a broken run): n whole boxes back
    const bool far = (y >= L) | (y < 0.0);
    const double whole = floor_of(y / L);
    const double n = far ? whole : 0.0;
    const double yf = y - n * L, xf = x - n * offset;
    y = far ? yf : y;
    x = far ? xf : x;
    const double yl = y - L;
    y = y >= L ? yl : y;
    x -= L * floor_of(x / L);
    const double xl = x - L;
    x = x >= L ? xl : x;  // x slightly below 0 rounds to L
  }

  // floor(a), every bit of it (-0, infinities and NaN included), in plain arithmetic: a vector
  // loop where std::floor is not (g++ vectorizes floor only without trapping math, and a
  // conversion to an integer under a condition stops it). Below 2^52, adding and taking back
  // 2^52 (with a's sign) rounds a to a whole number t; floor is t, or t - 1 where t rounded up.
  // |a| >= 2^52 is already whole, as are +-0; a NaN stays a NaN.
  KOKKOS_FORCEINLINE_FUNCTION static double floor_of(double a) {
    const double big = 4503599627370496.0;  // 2^52
    const bool small = (a > -big) & (a < big);
    const double m = a < 0.0 ? -big : big;
    const double t = (a + m) - m;
    const double f = t > a ? t - 1.0 : t;
    return small & (a != 0.0) ? f : a;
  }

  // Advance the offset by one strain increment, modulo L.
  void advance(double dgamma) {
    offset += dgamma * L;
    offset = std::fmod(offset, L);
    if (offset < 0.0) offset += L;
  }
};

}  // namespace sheardem
