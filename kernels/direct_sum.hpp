// Kernels of the spectrum stage (docs/spectrum.md): sheared unit coordinates and the exact
// direct sum F(n) = sum_i (vx_i + i vy_i) exp(-2 pi i (n_x u_i + n_y v_i)) on a list of
// Lees-Edwards-compatible modes, u = frac((x - (s/L) y) / L), v = frac(y / L).
#pragma once
#include "core/kokkos_compat.hpp"

namespace sheardem::spectrum {

// u, v in [0, 1): positions in sheared coordinates (x' = x - shear * y with shear = s / L),
// scaled by L, where plane waves exp(2 pi i (n_x u + n_y v)) are the LE-periodic ones.
template <class ExecSpace, class VX, class VU>
void sheared_coordinates(const VX& x, const VX& y, int n, double L, double shear, const VU& u,
                         const VU& v) {
  const double inv_l = 1.0 / L;
  Kokkos::parallel_for(
      "sheardem::Spectrum::sheared_coordinates", Kokkos::RangePolicy<ExecSpace>(0, n),
      KOKKOS_LAMBDA(const int i) {
        double a = (x(i) - shear * y(i)) * inv_l;
        double b = y(i) * inv_l;
        a -= kmath::floor(a);
        b -= kmath::floor(b);
        if (a >= 1.0) a = 0.0;
        if (b >= 1.0) b = 0.0;
        u(i) = a;
        v(i) = b;
      });
}

// out(2 m), out(2 m + 1) = Re, Im F(mode m), modes (mx(m), my(m)) integers. One work item per
// mode, particles summed in order (the same result on every backend, to rounding of sin/cos).
// The phase is reduced to [0, 1) turns before the sine, so large k lose no digits.
template <class ExecSpace, class VU, class VW, class VM, class VO>
void direct_sum(const VU& u, const VU& v, const VW& wx, const VW& wy, int n, const VM& mx,
                const VM& my, int n_modes, const VO& out) {
  Kokkos::parallel_for(
      "sheardem::Spectrum::direct_sum", Kokkos::RangePolicy<ExecSpace>(0, n_modes),
      KOKKOS_LAMBDA(const int m) {
        const double ax = double(mx(m)), ay = double(my(m));
        double re = 0.0, im = 0.0;
        for (int i = 0; i < n; ++i) {
          double t = ax * u(i) + ay * v(i);
          t -= kmath::floor(t);
          const double ph = 2.0 * kPi * t;
          const double c = kmath::cos(ph), s = kmath::sin(ph);
          // (wx + i wy)(c - i s)
          re += wx(i) * c + wy(i) * s;
          im += wy(i) * c - wx(i) * s;
        }
        out(2 * m) = re;
        out(2 * m + 1) = im;
      });
}

}  // namespace sheardem::spectrum
