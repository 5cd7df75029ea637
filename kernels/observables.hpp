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
  // cumulative since the last clear, sums over pairs (and particles for SLLOD work)
  double work = 0, diss_n = 0, diss_t = 0, diss_s = 0;
};

// The slots of the one reduction: the kinetic sums, then the instant and cumulative tallies of
// fields.hpp in their own order.
namespace total {
enum Slot : int { mcxx = 0, mcxy, mcyy, iww, spin, iw, inertia, n_kinetic };
constexpr int instant0 = n_kinetic, cumulative0 = instant0 + tally::n_instant;
constexpr int n = cumulative0 + tally::n_cumulative;
}  // namespace total

// Sum everything (pure: the cumulative tallies stay; clear_cumulative zeroes them).
template <class ExecSpace>
Totals reduce_totals(const System<ExecSpace>& sys) {
  auto vx = sys.vx;
  auto vy = sys.vy;
  auto w = sys.omega;
  auto d = sys.diameter;
  auto ins = sys.instant;
  auto cum = sys.cumulative;
  const double m = sys.mass;
  Sums<total::n> s;
  Kokkos::parallel_reduce(
      "sheardem::Observables::totals", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, Sums<total::n>& a) {
        const double inertia = m * d(i) * d(i) / 8.0;
        a.v[total::mcxx] += m * vx(i) * vx(i);
        a.v[total::mcxy] += m * vx(i) * vy(i);
        a.v[total::mcyy] += m * vy(i) * vy(i);
        a.v[total::iww] += inertia * w(i) * w(i);
        a.v[total::spin] += w(i);
        a.v[total::iw] += inertia * w(i);
        a.v[total::inertia] += inertia;
        for (int k = 0; k < int(tally::n_instant); ++k) a.v[total::instant0 + k] += ins(i, k);
        for (int k = 0; k < int(tally::n_cumulative); ++k) a.v[total::cumulative0 + k] += cum(i, k);
      },
      Kokkos::Sum<Sums<total::n>>(s));
  Totals t;
  t.mcxx = s.v[total::mcxx];
  t.mcxy = s.v[total::mcxy];
  t.mcyy = s.v[total::mcyy];
  t.iww = s.v[total::iww];
  t.spin = s.v[total::spin];
  t.iw = s.v[total::iw];
  t.inertia = s.v[total::inertia];
  const double* in = s.v + total::instant0;
  t.pxx = in[tally::pxx];
  t.pxy = in[tally::pxy];
  t.pyx = in[tally::pyx];
  t.pyy = in[tally::pyy];
  t.elastic_n = in[tally::elastic_normal];
  t.elastic_t = in[tally::elastic_tangential];
  t.contacts = in[tally::contacts];
  t.sliding = in[tally::sliding];
  const double* cu = s.v + total::cumulative0;
  t.work = cu[tally::shear_work];
  t.diss_n = cu[tally::diss_normal];
  t.diss_t = cu[tally::diss_tangential];
  t.diss_s = cu[tally::diss_sliding];
  return t;
}

// Zero the cumulative tallies (after the budget has taken them).
template <class ExecSpace>
void clear_cumulative(const System<ExecSpace>& sys) {
  Kokkos::deep_copy(sys.cumulative, 0.0);
}

}  // namespace sheardem
