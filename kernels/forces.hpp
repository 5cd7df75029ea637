// Contact forces: each pair is evaluated once, by its owner (the lower index, kernels/
// neighbor_list.hpp), without atomics on any backend, in one of two shapes:
//   gather (GPU; any backend): one work item per particle in two kernels,
//     pairs:  particle i walks its owner slots (partners j > i): contact law, spring update, its
//             own force and torque, every pair tally, and the partner's share left in the slot;
//     gather: particle j adds the shares left for it by its owners i < j (reverse(j, k)).
//   newton (host backends): Newton's third law in one pass over the list's stripes of cell rows
//     (neighbor_list.hpp): a particle adds its share straight into its partner's force. Stripes
//     of one colour never write the same particle, so the colours run one after the other and
//     the stripes of a colour in parallel; every force is summed in the same order (colour,
//     stripe, place in the stripe) whatever the thread count. No shares, no second pass.
// Both give every force in a fixed order, so a run is bitwise the same on every thread count;
// the two shapes add the same terms in different orders (equal to rounding: test_golden).
// (Over 400 lines because the two shapes share the law's call, the tallies and the context: one
// file owns how a pair becomes forces.)
#pragma once
#include <type_traits>

#include "kernels/neighbor_list.hpp"
#include "physics/contact_law.hpp"

namespace sheardem {

struct ForceOptions {
  double dt = 0.0;
  double dgamma = 0.0;       // strain increment of the coming affine shift (shear work)
  bool cumulative = true;    // add this step's shear work and dissipation
  bool instant = false;      // write virial, elastic energy and contact counts

  // A time step: springs advance by dt; the budget tallies if asked; instant tallies at output.
  static ForceOptions step(double dt, double dgamma, bool budget, bool instant) {
    return ForceOptions{dt, dgamma, budget, instant};
  }
  // The forces and instant tallies of a state, springs not advanced (dt = 0), no budget.
  static ForceOptions state() { return ForceOptions{0.0, 0.0, false, true}; }
  // Forces only (relaxation).
  static ForceOptions forces_only() { return ForceOptions{0.0, 0.0, false, false}; }
};

enum class ForceKernel { gather, newton };

// The shape a backend uses by default: newton where the memory is the host's, gather elsewhere.
template <class ExecSpace>
constexpr ForceKernel default_force_kernel() {
  return std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value ? ForceKernel::newton
                                                                                    : ForceKernel::gather;
}

// The pair tallies one owner accumulates over its slots (Cumulative / Instant are compile-time,
// so a step without tallies carries none of their arithmetic), then writes to its rows.
template <bool Cumulative, bool Instant>
struct OwnerTallies {
  double work = 0.0, dn = 0.0, dtan = 0.0, dsl = 0.0;
  double pxx = 0.0, pxy = 0.0, pyx = 0.0, pyy = 0.0, en = 0.0, et = 0.0, nct = 0.0, nsl = 0.0;

  // a slot evaluated by the law (touching, or a spring being cleared)
  KOKKOS_INLINE_FUNCTION void add(const ContactInput& in, const ContactOutput& c, const ContactLaw& law,
                                  double dgamma) {
    if constexpr (Cumulative) dtan += c.diss_tangential;  // also spends a cleared spring's energy
    if (!c.touching) return;
    if constexpr (Cumulative) {
      work -= dgamma * in.dy * c.fx;
      dn += c.diss_normal;
      dsl += c.diss_sliding;
    }
    if constexpr (Instant) {
      pxx += in.dx * c.fx;
      pxy += in.dx * c.fy;
      pyx += in.dy * c.fx;
      pyy += in.dy * c.fy;
      en += 0.5 * law.k_n * c.xi * c.xi;
      et += 0.5 * law.k_t * (c.sx * c.sx + c.sy * c.sy);
      nct += 1.0;
      nsl += c.sliding ? 1.0 : 0.0;
    }
  }

  template <class Cum, class Ins>
  KOKKOS_INLINE_FUNCTION void write(int i, const Cum& cum, const Ins& ins) const {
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
  }
};

// What every owner slot needs, by value (the Views are handles): the state, the list, the law.
template <class ExecSpace>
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
  ContactLaw law;
  double dt, dgamma;

  PairContext(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& b, const ContactLaw& l,
              const ForceOptions& opt)
      : x(sys.x), y(sys.y), vx(sys.vx), vy(sys.vy), w(sys.omega), d(sys.diameter), fx(sys.fx), fy(sys.fy),
        tq(sys.torque), cum(sys.cumulative), ins(sys.instant), count(list.count), first_owned(list.first_owned),
        nb(list.neighbors), lsx(list.spring_x), lsy(list.spring_y), box(b), law(l), dt(opt.dt), dgamma(opt.dgamma) {}

  // The owner i's data, read once per row.
  struct Owner {
    double x, y, vx, vy, r, w;
  };
  KOKKOS_INLINE_FUNCTION Owner owner(int i) const { return Owner{x(i), y(i), vx(i), vy(i), 0.5 * d(i), w(i)}; }

  // Slot k of owner i: false when the pair is apart with no spring (most slots: nothing to do);
  // otherwise the law's output, the spring stored back, `in` holding the pair's geometry.
  KOKKOS_INLINE_FUNCTION bool evaluate(int i, int k, int j, const Owner& o, ContactInput& in,
                                       ContactOutput& c) const {
    in.dx = o.x - x(j);
    in.dy = o.y - y(j);
    box.minimum_image(in.dx, in.dy);
    in.ri = o.r;
    in.rj = 0.5 * d(j);
    in.sx = lsx(i, k);
    in.sy = lsy(i, k);
    const double rsum = in.ri + in.rj;
    if (in.dx * in.dx + in.dy * in.dy >= rsum * rsum && in.sx == 0.0 && in.sy == 0.0) return false;
    // full velocities: peculiar parts plus the mean-flow difference rate * dy e_x
    in.dvx = (o.vx - vx(j)) + box.rate * in.dy;
    in.dvy = o.vy - vy(j);
    in.wi = o.w;
    in.wj = w(j);
    c = law.evaluate(in, dt);
    lsx(i, k) = c.sx;
    lsy(i, k) = c.sy;
    return true;
  }
};

// gather, pass 1: owners' own forces and the partners' shares in the slots
template <class ExecSpace, bool Cumulative, bool Instant>
void compute_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                         const ContactLaw& law, const ForceOptions& opt) {
  const PairContext<ExecSpace> ctx(sys, list, box, law, opt);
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
          tally.add(in, c, ctx.law, ctx.dgamma);
          if (!c.touching) continue;
          f_x += c.fx;
          f_y += c.fy;
          t += c.ti;
        }
        ctx.fx(i) = f_x;
        ctx.fy(i) = f_y;
        ctx.tq(i) = t;
        tally.write(i, ctx.cum, ctx.ins);
      });
}

// gather, pass 2: each particle adds the shares its owners left for it
template <class ExecSpace>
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
          t += ptj(i, s);
        }
        fx(j) = f_x;
        fy(j) = f_y;
        tq(j) = t;
      });
}

// newton: the stripes of one colour, each particle's own sum and its partners' shares at once
template <class ExecSpace, bool Cumulative, bool Instant>
void newton_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                        const ContactLaw& law, const ForceOptions& opt, int colour) {
  const PairContext<ExecSpace> ctx(sys, list, box, law, opt);
  auto order = list.stripe_order;
  auto offset = list.stripe_offset;
  Kokkos::parallel_for(
      "sheardem::Force::newton", Kokkos::RangePolicy<ExecSpace>(0, list.stripes / 2),
      KOKKOS_LAMBDA(const int half_stripe) {
        const int s = 2 * half_stripe + colour;
        for (int p = offset(s); p < offset(s + 1); ++p) {
          const int i = order(p);
          double f_x = 0.0, f_y = 0.0, t = 0.0;
          OwnerTallies<Cumulative, Instant> tally;
          const auto o = ctx.owner(i);
          ContactInput in;
          ContactOutput c;
          for (int k = ctx.first_owned(i); k < ctx.count(i); ++k) {
            const int j = ctx.nb(i, k);
            if (!ctx.evaluate(i, k, j, o, in, c)) continue;
            tally.add(in, c, ctx.law, ctx.dgamma);
            if (!c.touching) continue;
            f_x += c.fx;
            f_y += c.fy;
            t += c.ti;
            ctx.fx(j) -= c.fx;
            ctx.fy(j) -= c.fy;
            ctx.tq(j) += c.tj;
          }
          ctx.fx(i) += f_x;
          ctx.fy(i) += f_y;
          ctx.tq(i) += t;
          tally.write(i, ctx.cum, ctx.ins);
        }
      });
}

// newton, vectorized (host, no instant tallies): per stripe, (a) the law on every owner slot of
// the stripe in one SIMD loop (no branch: separated pairs give zeros, physics/contact_law.hpp),
// values left in the slot scratch; (b) the same sums as newton_pair_forces, in the same order.
// Adding a separated pair's zeros changes no bit, so (a)+(b) = newton_pair_forces.
template <class ExecSpace, bool Cumulative>
struct NewtonVectorStripes {
  using sys_t = System<ExecSpace>;
  typename sys_t::template view<double*> fx, fy, tq;
  typename sys_t::template view<double**> cum;
  Kokkos::View<int*, typename ExecSpace::memory_space> order, offset, begin;
  const double *x, *y, *vx, *vy, *w, *d;            // the state
  const int *si, *sj, *sq;                           // the flat owner slots
  double *lsx, *lsy;                                 // the springs, in their rows
  double *ofx, *ofy, *oti, *otj, *owork, *odn, *odt, *ods, *osx, *osy;  // the slot scratch
  Box box;
  ContactLaw law;
  double dt, dgamma;
  int colour;

  NewtonVectorStripes(const sys_t& sys, const NeighborList<ExecSpace>& l, const Box& b, const ContactLaw& cl,
                      const ForceOptions& opt, int c)
      : fx(sys.fx), fy(sys.fy), tq(sys.torque), cum(sys.cumulative), order(l.stripe_order), offset(l.stripe_offset),
        begin(l.owned_begin), x(sys.x.data()), y(sys.y.data()), vx(sys.vx.data()), vy(sys.vy.data()),
        w(sys.omega.data()), d(sys.diameter.data()), si(l.slot_i.data()), sj(l.slot_j.data()), sq(l.slot_q.data()),
        lsx(l.spring_x.data()), lsy(l.spring_y.data()), ofx(l.slot_fx.data()), ofy(l.slot_fy.data()),
        oti(l.slot_ti.data()), otj(l.slot_tj.data()), owork(l.slot_work.data()), odn(l.slot_dn.data()),
        odt(l.slot_dt.data()), ods(l.slot_ds.data()), osx(l.slot_sx.data()), osy(l.slot_sy.data()), box(b), law(cl),
        dt(opt.dt), dgamma(opt.dgamma), colour(c) {}

  void operator()(const int half_stripe) const {
    const int s = 2 * half_stripe + colour;
    const int p0 = offset(s), p1 = offset(s + 1);
    evaluate(begin(p0), begin(p1));
    sum(p0, p1);
  }

  // (a) slots [t0, t1): the law, results to the scratch
  void evaluate(const int t0, const int t1) const {
    // locals, so that the loop's stores cannot be taken to change them
    const double *__restrict x_ = x, *__restrict y_ = y, *__restrict vx_ = vx, *__restrict vy_ = vy;
    const double *__restrict w_ = w, *__restrict d_ = d;
    const int *__restrict si_ = si, *__restrict sj_ = sj, *__restrict sq_ = sq;
    const double *__restrict lsx_ = lsx, *__restrict lsy_ = lsy;
    double *__restrict ofx_ = ofx, *__restrict ofy_ = ofy, *__restrict oti_ = oti, *__restrict otj_ = otj;
    double *__restrict owork_ = owork, *__restrict odn_ = odn, *__restrict odt_ = odt, *__restrict ods_ = ods;
    double *__restrict osx_ = osx, *__restrict osy_ = osy;
    const Box b = box;
    const ContactLaw cl = law;
    const double dt_ = dt, dgamma_ = dgamma;
#pragma omp simd
    for (int t = t0; t < t1; ++t) {
      const int i = si_[t], j = sj_[t], q = sq_[t];
      ContactInput in;
      in.dx = x_[i] - x_[j];
      in.dy = y_[i] - y_[j];
      b.minimum_image(in.dx, in.dy);
      in.ri = 0.5 * d_[i];
      in.rj = 0.5 * d_[j];
      in.sx = lsx_[q];
      in.sy = lsy_[q];
      in.dvx = (vx_[i] - vx_[j]) + b.rate * in.dy;
      in.dvy = vy_[i] - vy_[j];
      in.wi = w_[i];
      in.wj = w_[j];
      const ContactOutput c = cl.evaluate(in, dt_);
      osx_[t] = c.sx;  // (a contiguous store; a scatter into the rows is slow on some CPUs)
      osy_[t] = c.sy;
      ofx_[t] = c.fx;
      ofy_[t] = c.fy;
      oti_[t] = c.ti;
      otj_[t] = c.tj;
      if constexpr (Cumulative) {
        const double work = dgamma_ * in.dy * c.fx;  // (zero when apart: c.fx = 0)
        owork_[t] = work;
        odn_[t] = c.diss_normal;
        odt_[t] = c.diss_tangential;
        ods_[t] = c.diss_sliding;
      }
    }
  }

  // (b) particles [p0, p1) of the stripe order: springs back to the rows, the sums
  void sum(const int p0, const int p1) const {
    for (int p = p0; p < p1; ++p) {
      const int i = order(p);
      double f_x = 0.0, f_y = 0.0, t = 0.0, work = 0.0, dn = 0.0, dtan = 0.0, dsl = 0.0;
      for (int u = begin(p); u < begin(p + 1); ++u) {
        const int j = sj[u], q = sq[u];
        lsx[q] = osx[u];
        lsy[q] = osy[u];
        if constexpr (Cumulative) dtan += odt[u];
        f_x += ofx[u];
        f_y += ofy[u];
        t += oti[u];
        if constexpr (Cumulative) {
          work -= owork[u];
          dn += odn[u];
          dsl += ods[u];
        }
        fx(j) -= ofx[u];
        fy(j) -= ofy[u];
        tq(j) += otj[u];
      }
      fx(i) += f_x;
      fy(i) += f_y;
      tq(i) += t;
      if constexpr (Cumulative) {
        cum(i, tally::shear_work) += work;
        cum(i, tally::diss_normal) += dn;
        cum(i, tally::diss_tangential) += dtan;
        cum(i, tally::diss_sliding) += dsl;
      }
    }
  }
};

template <class ExecSpace, bool Cumulative>
void newton_vector_pair_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                               const ContactLaw& law, const ForceOptions& opt, int colour) {
  Kokkos::parallel_for("sheardem::Force::newton_vector", Kokkos::RangePolicy<ExecSpace>(0, list.stripes / 2),
                       NewtonVectorStripes<ExecSpace, Cumulative>(sys, list, box, law, opt, colour));
}

// F = 0 and T = 0 (the newton kernel adds into them), one pass
template <class ExecSpace>
void clear_forces(const System<ExecSpace>& sys) {
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto tq = sys.torque;
  Kokkos::parallel_for(
      "sheardem::Force::clear", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        fx(i) = 0.0;
        fy(i) = 0.0;
        tq(i) = 0.0;
      });
}

template <class ExecSpace, bool Cumulative, bool Instant>
void compute_forces_as(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                       const ContactLaw& law, const ForceOptions& opt, ForceKernel kernel) {
  // newton is a host shape (a work item per stripe, a host SIMD loop); elsewhere gather
  constexpr bool host = std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value;
  if constexpr (host) {
    if (kernel == ForceKernel::newton && list.stripes >= 2) {
      clear_forces(sys);
      for (int colour = 0; colour < 2; ++colour) {
        if constexpr (!Instant) newton_vector_pair_forces<ExecSpace, Cumulative>(sys, list, box, law, opt, colour);
        else newton_pair_forces<ExecSpace, Cumulative, Instant>(sys, list, box, law, opt, colour);
      }
      return;
    }
  }
  compute_pair_forces<ExecSpace, Cumulative, Instant>(sys, list, box, law, opt);
  gather_pair_forces(sys, list);
}

// F, torques and the asked tallies of the current state; the springs advance by opt.dt.
template <class ExecSpace>
void compute_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                    const ContactLaw& law, const ForceOptions& opt,
                    ForceKernel kernel = default_force_kernel<ExecSpace>()) {
  if (opt.cumulative) {
    if (opt.instant) compute_forces_as<ExecSpace, true, true>(sys, list, box, law, opt, kernel);
    else compute_forces_as<ExecSpace, true, false>(sys, list, box, law, opt, kernel);
  } else {
    if (opt.instant) compute_forces_as<ExecSpace, false, true>(sys, list, box, law, opt, kernel);
    else compute_forces_as<ExecSpace, false, false>(sys, list, box, law, opt, kernel);
  }
}

}  // namespace sheardem
