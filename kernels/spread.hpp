// Spreading of the type-1 NUFFT (docs/spectrum.md): each particle adds (vx + i vy) psi(j - nf u)
// to the w x w points j of an nfx x nfy periodic fine grid around it (row-major, re/im
// interleaved, the layout the FFT takes), with the exponential-of-semicircle kernel psi.
// Atomic adds: the order of the sums, so the last bits, depend on the backend's scheduling.
#pragma once
#include "core/kokkos_compat.hpp"

namespace sheardem::spectrum {

constexpr int kMaxKernelWidth = 16;

template <class ExecSpace, class VU, class VW, class VG>
void spread(const VU& u, const VU& v, const VW& wx, const VW& wy, int n, int nfx, int nfy,
            int width, double beta, const VG& grid) {
  Kokkos::parallel_for(
      "sheardem::Spectrum::spread", Kokkos::RangePolicy<ExecSpace>(0, n),
      KOKKOS_LAMBDA(const int i) {
        double kx[kMaxKernelWidth], ky[kMaxKernelWidth];
        const double half = 0.5 * width;
        const double fx = u(i) * nfx, fy = v(i) * nfy;
        // first grid point with j - f > -w/2
        const int ix0 = int(kmath::floor(fx - half)) + 1;
        const int iy0 = int(kmath::floor(fy - half)) + 1;
        for (int j = 0; j < width; ++j) {
          const double zx = (ix0 + j - fx) / half, zy = (iy0 + j - fy) / half;
          const double qx = 1.0 - zx * zx, qy = 1.0 - zy * zy;
          kx[j] = qx > 0 ? kmath::exp(beta * (kmath::sqrt(qx) - 1.0)) : 0.0;
          ky[j] = qy > 0 ? kmath::exp(beta * (kmath::sqrt(qy) - 1.0)) : 0.0;
        }
        const double ax = wx(i), ay = wy(i);
        for (int a = 0; a < width; ++a) {
          int gx = ix0 + a;
          gx = gx < 0 ? gx + nfx : (gx >= nfx ? gx - nfx : gx);
          const double rx = ax * kx[a], ry = ay * kx[a];
          const long row = long(gx) * nfy;
          for (int b = 0; b < width; ++b) {
            int gy = iy0 + b;
            gy = gy < 0 ? gy + nfy : (gy >= nfy ? gy - nfy : gy);
            const long idx = 2 * (row + gy);
            Kokkos::atomic_add(&grid(idx), rx * ky[b]);
            Kokkos::atomic_add(&grid(idx + 1), ry * ky[b]);
          }
        }
      });
}

}  // namespace sheardem::spectrum
