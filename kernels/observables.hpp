// Reductions of the System to the numbers of one time-series row. Read at output steps only.
#pragma once
#include "system/system.hpp"

namespace sheardem {

struct Totals {
  // kinetic (nonaffine velocities), sums over particles
  double mcxx = 0, mcxy = 0, mcyy = 0;  // sum m c_a c_b
  double iww = 0;                        // sum I w^2
  double spin = 0;                       // sum w
  double iw = 0, inertia = 0;            // sum I w, sum I
  // instantaneous contact tallies, sums over pairs
  double pxx = 0, pxy = 0, pyx = 0, pyy = 0, elastic_n = 0, elastic_t = 0, contacts = 0, sliding = 0;
  // cumulative since the last flush, sums over pairs (and particles for SLLOD work)
  double work = 0, diss_n = 0, diss_t = 0, diss_s = 0;
};

// Sum everything; with `flush` the cumulative tallies are zeroed after being read.
template <class ExecSpace>
Totals reduce_totals(const System<ExecSpace>& sys, bool flush) {
  auto vx = sys.vx;
  auto vy = sys.vy;
  auto w = sys.omega;
  auto d = sys.diameter;
  auto ins = sys.instant;
  auto cum = sys.cumulative;
  const double m = sys.mass;
  Sums<19> s;
  Kokkos::parallel_reduce(
      "sheardem::Observables::totals", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, Sums<19>& a) {
        a.v[0] += m * vx(i) * vx(i);
        a.v[1] += m * vx(i) * vy(i);
        a.v[2] += m * vy(i) * vy(i);
        a.v[3] += m * d(i) * d(i) / 8.0 * w(i) * w(i);
        a.v[4] += w(i);
        a.v[17] += m * d(i) * d(i) / 8.0 * w(i);
        a.v[18] += m * d(i) * d(i) / 8.0;
        for (int k = 0; k < int(tally::n_instant); ++k) a.v[5 + k] += ins(i, k);
        for (int k = 0; k < int(tally::n_cumulative); ++k) a.v[13 + k] += cum(i, k);
      },
      Kokkos::Sum<Sums<19>>(s));
  if (flush) Kokkos::deep_copy(sys.cumulative, 0.0);
  Totals t;
  t.mcxx = s.v[0];
  t.mcxy = s.v[1];
  t.mcyy = s.v[2];
  t.iww = s.v[3];
  t.spin = s.v[4];
  t.pxx = s.v[5];
  t.pxy = s.v[6];
  t.pyx = s.v[7];
  t.pyy = s.v[8];
  t.elastic_n = s.v[9];
  t.elastic_t = s.v[10];
  t.contacts = s.v[11];
  t.sliding = s.v[12];
  t.work = s.v[13];
  t.diss_n = s.v[14];
  t.diss_t = s.v[15];
  t.diss_s = s.v[16];
  t.iw = s.v[17];
  t.inertia = s.v[18];
  return t;
}

}  // namespace sheardem
