// The gather shape of the force kernels (kernels/forces.hpp; the GPU's, any backend): one work
// item per particle in two kernels,
//   pairs:  particle i walks its owner slots (partners j > i): the law, the spring update, its own
//           force and torque, every pair tally, and the partner's share left in the slot;
//   gather: particle j adds the shares left for it by its owners i < j (reverse(j, k)).
#pragma once
#include "kernels/force_options.hpp"
#include "kernels/neighbor_list.hpp"
#include "kernels/pair_tallies.hpp"

namespace sheardem {

// What every owner slot needs, by value (the Views are handles): the state, the list, the law.
template <class ExecSpace, class Law>
struct PairContext {
  using system_type = System<ExecSpace>;
  using memory_space = typename ExecSpace::memory_space;
  typename system_type::template view<double*> x, y, vx, vy, w, d;
  typename system_type::template view<double*> fx, fy, tq;     // the outputs
  typename system_type::template view<double**> cum, ins;      // the owners' tallies
  Kokkos::View<int*, memory_space> count, first_owned;
  Kokkos::View<int**, memory_space> nb;
  Kokkos::View<double**, memory_space> lsx, lsy;
  Box box;
  Law law;
  double dt, dgamma;

  PairContext(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list,
              const typename PairSprings<ExecSpace>::Rows& springs, const Box& b, const Law& l, const ForceOptions& opt)
      : x(sys.x), y(sys.y), vx(sys.vx), vy(sys.vy), w(sys.omega), d(sys.diameter), fx(sys.fx), fy(sys.fy),
        tq(sys.torque), cum(sys.cumulative), ins(sys.instant), count(list.count), first_owned(list.first_owned),
        nb(list.neighbors), lsx(springs.x), lsy(springs.y), box(b), law(l), dt(opt.dt), dgamma(opt.dgamma) {}

  // The owner i's data, read once per row.
  struct Owner {
    double x, y, vx, vy, r, w;
  };
  KOKKOS_INLINE_FUNCTION Owner owner(int i) const { return Owner{x(i), y(i), vx(i), vy(i), 0.5 * d(i), w(i)}; }

  // Slot k of owner i: false when the pair is apart with no spring (most slots: nothing to do);
  // otherwise the law's output, the spring stored back, `in` holding the pair's geometry. (A scene
  // without friction, Models<Law>::springs false, reads and writes no springs: they stay 0.)
  KOKKOS_INLINE_FUNCTION bool evaluate(int i, int k, int j, const Owner& o, ContactInput& in,
                                       ContactOutput& c) const {
    constexpr bool springs = Models<Law>::springs;
    in.dx = o.x - x(j);
    in.dy = o.y - y(j);
    box.minimum_image(in.dx, in.dy);
    in.ri = o.r;
    in.rj = 0.5 * d(j);
    in.sx = springs ? lsx(i, k) : 0.0;
    in.sy = springs ? lsy(i, k) : 0.0;
    const double reach = law.reach(in.ri, in.rj);  // (beyond it with no spring: exact zeros)
    if (in.dx * in.dx + in.dy * in.dy >= reach * reach && in.sx == 0.0 && in.sy == 0.0) return false;
    // full velocities: peculiar parts plus the mean-flow difference rate * dy e_x
    in.dvx = (o.vx - vx(j)) + box.rate * in.dy;
    in.dvy = o.vy - vy(j);
    in.wi = o.w;
    in.wj = w(j);
    c = law.evaluate(in, dt);
    if constexpr (springs) {
      lsx(i, k) = c.sx;
      lsy(i, k) = c.sy;
    }
    return true;
  }
};

// gather, pass 1: owners' own forces and the partners' shares in the slots
template <class ExecSpace, class Law, bool Cumulative, bool Instant>
void compute_pair_forces(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list, const Box& box,
                         const Law& law, const ForceOptions& opt) {
  const PairContext<ExecSpace, Law> ctx(sys, list, list.springs.rows(), box, law, opt);
  auto pfx = list.pair_fx;
  auto pfy = list.pair_fy;
  auto ptj = list.pair_tj;
  Kokkos::parallel_for(
      "sheardem::Force::pairs", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        double f_x = 0.0, f_y = 0.0, t = 0.0;
        OwnerTallies<Cumulative, Instant> tally;
        const auto o = ctx.owner(i);
        ContactInput in;
        ContactOutput c;
        for (int k = ctx.first_owned(i); k < ctx.count(i); ++k) {
          if (!ctx.evaluate(i, k, ctx.nb(i, k), o, in, c)) {
            pfx(i, k) = 0.0;
            pfy(i, k) = 0.0;
            ptj(i, k) = 0.0;
            continue;
          }
          pfx(i, k) = c.fx;  // zero when not touching
          pfy(i, k) = c.fy;
          ptj(i, k) = c.tj;
          tally.add(PairTerms::of(in, c, ctx.dgamma));
          if (!c.touching) continue;
          f_x += c.fx;
          f_y += c.fy;
          if constexpr (Models<Law>::torques) t += c.ti;
        }
        ctx.fx(i) = f_x;
        ctx.fy(i) = f_y;
        ctx.tq(i) = t;
        tally.write(i, ctx.cum, ctx.ins);
      });
}

// gather, pass 2: each particle adds the shares its owners left for it (and, with Torques, theirs)
template <class ExecSpace, bool Torques>
void gather_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list) {
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto tq = sys.torque;
  auto first_owned = list.first_owned;
  auto nb = list.neighbors;
  auto rev = list.reverse;
  auto pfx = list.pair_fx;
  auto pfy = list.pair_fy;
  auto ptj = list.pair_tj;
  Kokkos::parallel_for(
      "sheardem::Force::gather", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int j) {
        double f_x = fx(j), f_y = fy(j), t = tq(j);
        for (int k = 0; k < first_owned(j); ++k) {
          const int i = nb(j, k), s = rev(j, k);
          f_x -= pfx(i, s);
          f_y -= pfy(i, s);
          if (Torques) t += ptj(i, s);
        }
        fx(j) = f_x;
        fy(j) = f_y;
        tq(j) = t;
      });
}

}  // namespace sheardem
