// Contact forces over the full neighbour list: one work item per particle, which owns its force,
// its torque, its springs and its tallies, so no atomics are needed on any backend.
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

template <class ExecSpace>
void compute_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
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
  auto nb = list.neighbors;
  auto lsx = list.spring_x;
  auto lsy = list.spring_y;
  const Box b = box;
  const ContactLaw cl = law;
  const ForceOptions o = opt;
  Kokkos::parallel_for(
      "sheardem::Force::contacts", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        double f_x = 0.0, f_y = 0.0, t = 0.0;
        double work = 0.0, dn = 0.0, dtan = 0.0, dsl = 0.0;
        double pxx = 0.0, pxy = 0.0, pyx = 0.0, pyy = 0.0, en = 0.0, et = 0.0, nct = 0.0, nsl = 0.0;
        ContactInput in;
        in.ri = 0.5 * d(i);
        in.wi = w(i);
        const double xi = x(i), yi = y(i), vxi = vx(i), vyi = vy(i);
        for (int k = 0; k < ncount(i); ++k) {
          const int j = nb(i, k);
          in.dx = xi - x(j);
          in.dy = yi - y(j);
          b.minimum_image(in.dx, in.dy);
          in.rj = 0.5 * d(j);
          in.sx = lsx(i, k);
          in.sy = lsy(i, k);
          const double rsum = in.ri + in.rj;
          // most slots are pairs apart with no spring: nothing to do, nothing to write
          if (in.dx * in.dx + in.dy * in.dy >= rsum * rsum && in.sx == 0.0 && in.sy == 0.0) continue;
          // full velocities: peculiar parts plus the mean-flow difference rate * dy e_x
          in.dvx = (vxi - vx(j)) + b.rate * in.dy;
          in.dvy = vyi - vy(j);
          in.wj = w(j);
          const ContactOutput c = cl.evaluate(in, o.dt);
          lsx(i, k) = c.sx;
          lsy(i, k) = c.sy;
          dtan += 0.5 * c.diss_tangential;  // also spends a cleared spring's energy
          if (!c.touching) continue;
          f_x += c.fx;
          f_y += c.fy;
          t += c.ti;
          // each pair is visited from both sides: half of every pair quantity to each
          work -= 0.5 * o.dgamma * in.dy * c.fx;
          dn += 0.5 * c.diss_normal;
          dsl += 0.5 * c.diss_sliding;
          if (o.instant) {
            pxx += 0.5 * in.dx * c.fx;
            pxy += 0.5 * in.dx * c.fy;
            pyx += 0.5 * in.dy * c.fx;
            pyy += 0.5 * in.dy * c.fy;
            en += 0.25 * cl.k_n * c.xi * c.xi;
            et += 0.25 * cl.k_t * (c.sx * c.sx + c.sy * c.sy);
            nct += 0.5;
            nsl += c.sliding ? 0.5 : 0.0;
          }
        }
        fx(i) = f_x;
        fy(i) = f_y;
        tq(i) = t;
        if (o.cumulative) {
          cum(i, tally::shear_work) += work;
          cum(i, tally::diss_normal) += dn;
          cum(i, tally::diss_tangential) += dtan;
          cum(i, tally::diss_sliding) += dsl;
        }
        if (o.instant) {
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

}  // namespace sheardem
