// Contact forces: each pair is evaluated once, by its owner (the lower index, kernels/
// neighbor_list.hpp), in two kernels and without atomics on any backend:
//   pairs:  particle i walks its owner slots (partners j > i): contact law, spring update, its own
//           force and torque, every pair tally (shear work, dissipation, virial, energies, counts),
//           and the partner's share of the force and torque left in the slot;
//   gather: particle j adds the shares left for it by its owners i < j (reverse(j, k)).
// Every sum runs in the sorted order of the rows, so the result is bitwise the same on every
// backend and thread count.
#pragma once
#include "kernels/neighbor_list.hpp"
#include "physics/contact_law.hpp"

namespace sheardem {

struct ForceOptions {
  double dt = 0.0;
  double dgamma = 0.0;       // strain increment of the coming affine shift (shear work)
  bool cumulative = true;    // add this step's shear work and dissipation
  bool instant = false;      // write virial, elastic energy and contact counts
};

// Cumulative / Instant are compile-time, so a step without tallies carries none of their arithmetic.
template <class ExecSpace, bool Cumulative, bool Instant>
void compute_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                         const ContactLaw& law, const ForceOptions& opt) {
  auto x = sys.x;
  auto y = sys.y;
  auto vx = sys.vx;
  auto vy = sys.vy;
  auto w = sys.omega;
  auto d = sys.diameter;
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto tq = sys.torque;
  auto cum = sys.cumulative;
  auto ins = sys.instant;
  auto ncount = list.count;
  auto half = list.half;
  auto nb = list.neighbors;
  auto lsx = list.spring_x;
  auto lsy = list.spring_y;
  auto pfx = list.pair_fx;
  auto pfy = list.pair_fy;
  auto ptj = list.pair_tj;
  const Box b = box;
  const ContactLaw cl = law;
  const ForceOptions o = opt;
  Kokkos::parallel_for(
      "sheardem::Force::pairs", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        (void)cum;  // captured here: CUDA's extended lambdas may not first-capture inside if constexpr
        (void)ins;
        double f_x = 0.0, f_y = 0.0, t = 0.0;
        double work = 0.0, dn = 0.0, dtan = 0.0, dsl = 0.0;
        double pxx = 0.0, pxy = 0.0, pyx = 0.0, pyy = 0.0, en = 0.0, et = 0.0, nct = 0.0, nsl = 0.0;
        ContactInput in;
        in.ri = 0.5 * d(i);
        in.wi = w(i);
        const double xi = x(i), yi = y(i), vxi = vx(i), vyi = vy(i);
        for (int k = half(i); k < ncount(i); ++k) {
          const int j = nb(i, k);
          in.dx = xi - x(j);
          in.dy = yi - y(j);
          b.minimum_image(in.dx, in.dy);
          in.rj = 0.5 * d(j);
          in.sx = lsx(i, k);
          in.sy = lsy(i, k);
          const double rsum = in.ri + in.rj;
          // most slots are pairs apart with no spring: nothing to do but clear the share
          if (in.dx * in.dx + in.dy * in.dy >= rsum * rsum && in.sx == 0.0 && in.sy == 0.0) {
            pfx(i, k) = 0.0;
            pfy(i, k) = 0.0;
            ptj(i, k) = 0.0;
            continue;
          }
          // full velocities: peculiar parts plus the mean-flow difference rate * dy e_x
          in.dvx = (vxi - vx(j)) + b.rate * in.dy;
          in.dvy = vyi - vy(j);
          in.wj = w(j);
          const ContactOutput c = cl.evaluate(in, o.dt);
          lsx(i, k) = c.sx;
          lsy(i, k) = c.sy;
          pfx(i, k) = c.fx;  // zero when not touching
          pfy(i, k) = c.fy;
          ptj(i, k) = c.tj;
          if constexpr (Cumulative) dtan += c.diss_tangential;  // also spends a cleared spring's energy
          if (!c.touching) continue;
          f_x += c.fx;
          f_y += c.fy;
          t += c.ti;
          if constexpr (Cumulative) {
            work -= o.dgamma * in.dy * c.fx;
            dn += c.diss_normal;
            dsl += c.diss_sliding;
          }
          if constexpr (Instant) {
            pxx += in.dx * c.fx;
            pxy += in.dx * c.fy;
            pyx += in.dy * c.fx;
            pyy += in.dy * c.fy;
            en += 0.5 * cl.k_n * c.xi * c.xi;
            et += 0.5 * cl.k_t * (c.sx * c.sx + c.sy * c.sy);
            nct += 1.0;
            nsl += c.sliding ? 1.0 : 0.0;
          }
        }
        fx(i) = f_x;
        fy(i) = f_y;
        tq(i) = t;
        if constexpr (Cumulative) {
          cum(i, tally::shear_work) += work;
          cum(i, tally::diss_normal) += dn;
          cum(i, tally::diss_tangential) += dtan;
          cum(i, tally::diss_sliding) += dsl;
        }
        if constexpr (Instant) {
          ins(i, tally::pxx) = pxx;
          ins(i, tally::pxy) = pxy;
          ins(i, tally::pyx) = pyx;
          ins(i, tally::pyy) = pyy;
          ins(i, tally::elastic_normal) = en;
          ins(i, tally::elastic_tangential) = et;
          ins(i, tally::contacts) = nct;
          ins(i, tally::sliding) = nsl;
        }
      });
}

template <class ExecSpace>
void gather_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list) {
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto tq = sys.torque;
  auto half = list.half;
  auto nb = list.neighbors;
  auto rev = list.reverse;
  auto pfx = list.pair_fx;
  auto pfy = list.pair_fy;
  auto ptj = list.pair_tj;
  Kokkos::parallel_for(
      "sheardem::Force::gather", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int j) {
        double f_x = fx(j), f_y = fy(j), t = tq(j);
        for (int k = 0; k < half(j); ++k) {
          const int i = nb(j, k), s = rev(j, k);
          f_x -= pfx(i, s);
          f_y -= pfy(i, s);
          t += ptj(i, s);
        }
        fx(j) = f_x;
        fy(j) = f_y;
        tq(j) = t;
      });
}

template <class ExecSpace>
void compute_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                    const ContactLaw& law, const ForceOptions& opt) {
  if (opt.cumulative) {
    if (opt.instant) compute_pair_forces<ExecSpace, true, true>(sys, list, box, law, opt);
    else compute_pair_forces<ExecSpace, true, false>(sys, list, box, law, opt);
  } else {
    if (opt.instant) compute_pair_forces<ExecSpace, false, true>(sys, list, box, law, opt);
    else compute_pair_forces<ExecSpace, false, false>(sys, list, box, law, opt);
  }
  gather_pair_forces(sys, list);
}

}  // namespace sheardem
