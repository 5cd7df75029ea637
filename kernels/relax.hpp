// Kernels of the initial relaxation: largest overlap, and one capped steepest-descent move.
#pragma once
#include "kernels/neighbor_list.hpp"
#include "system/pair.hpp"

namespace sheardem {

template <class ExecSpace>
double max_overlap(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box) {
  auto x = sys.x;
  auto y = sys.y;
  auto d = sys.diameter;
  auto ncount = list.count;
  auto nb = list.neighbors;
  const Box b = box;
  double most = 0.0;
  Kokkos::parallel_reduce(
      "sheardem::Relax::max_overlap", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, double& m) {
        for (int k = 0; k < ncount(i); ++k) {
          const int j = nb(i, k);
          const PairSeparation r = pair_separation(b, x(i), y(i), x(j), y(j));
          const double xi = contact_distance(d(i), d(j)) - kmath::sqrt(r.r2());
          if (xi > m) m = xi;
        }
      },
      Kokkos::Max<double>(most));
  return most;
}

// x += alpha F, the step capped at `cap`; returns max |dr|^2 since the last rebuild.
template <class ExecSpace>
double descend(const System<ExecSpace>& sys, const Box& box, double alpha, double cap) {
  auto x = sys.x;
  auto y = sys.y;
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto drx = sys.drx;
  auto dry = sys.dry;
  const Box b = box;
  double most = 0.0;
  Kokkos::parallel_reduce(
      "sheardem::Relax::descend", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, double& m) {
        double sx = alpha * fx(i), sy = alpha * fy(i);
        const double s = kmath::sqrt(sx * sx + sy * sy);
        if (s > cap) {
          sx *= cap / s;
          sy *= cap / s;
        }
        double xi = x(i) + sx, yi = y(i) + sy;
        b.wrap(xi, yi);
        x(i) = xi;
        y(i) = yi;
        drx(i) += sx;
        dry(i) += sy;
        const double r2 = drx(i) * drx(i) + dry(i) * dry(i);
        const double v = (r2 == r2) ? r2 : 1e300;
        if (v > m) m = v;
      },
      Kokkos::Max<double>(most));
  return most;
}

}  // namespace sheardem
