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
#include <stdexcept>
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

// What runs right after the forces (compute_forces' tail): on the host's newton shape in the
// forces' own parallel region after a team barrier, a chunk at a time (chunks(), chunk(c));
// elsewhere as its own kernel (launch()). The second half kick is one (kernels/integrate.hpp).
struct NoTail {
  int chunks() const { return 0; }
  void chunk(int) const {}
  void launch() const {}
};

// The shape a backend uses by default: newton where the memory is the host's, gather elsewhere.
template <class ExecSpace>
constexpr ForceKernel default_force_kernel() {
  return std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value ? ForceKernel::newton
                                                                                    : ForceKernel::gather;
}

// What one pair gives the tallies: from the law's output (gather) or from the slot scratch the
// law's SIMD loop left (newton). A separated pair gives zeros (the law's selects), so every term is
// added unconditionally (adding +-0 to a sum changes no bit of it) but the counts.
struct PairTerms {
  double dx, dy;              // r_i - r_j (minimum image)
  double fx, fy;              // force on i
  double en, et;              // elastic energy of the normal and the tangential spring (the law's)
  double work;                // dgamma dy fx (shear work on the pair: subtracted)
  double dn, dt, ds;          // dissipation: normal, tangential, sliding
  bool touching, sliding;
  KOKKOS_INLINE_FUNCTION static PairTerms of(const ContactInput& in, const ContactOutput& c, double dgamma) {
    return PairTerms{in.dx,         in.dy,         c.fx,          c.fy,
                     c.elastic_normal, c.elastic_tangential, dgamma * in.dy * c.fx, c.diss_normal,
                     c.diss_tangential, c.diss_sliding, c.touching, c.sliding};
  }
};

// The pair tallies one owner accumulates over its slots (Cumulative / Instant are compile-time,
// so a step without tallies carries none of their arithmetic), then writes to its rows.
template <bool Cumulative, bool Instant>
struct OwnerTallies {
  double c[tally::n_cumulative] = {};  // the cumulative ones, by tally index
  double pxx = 0.0, pxy = 0.0, pyx = 0.0, pyy = 0.0, en = 0.0, et = 0.0, nct = 0.0, nsl = 0.0;

  // What a pair adds to its owner's cumulative tallies, by tally index (the shear work on the
  // pair is subtracted: s + (-w) is s - w, bit for bit). The one place of this mapping (the
  // newton kernel's flat sums use it too).
  KOKKOS_INLINE_FUNCTION static void cumulative_terms(const PairTerms& p, double (&v)[tally::n_cumulative]) {
    v[tally::shear_work] = -p.work;
    v[tally::diss_normal] = p.dn;
    v[tally::diss_tangential] = p.dt;
    v[tally::diss_sliding] = p.ds;
  }

  // a slot evaluated by the law (touching, or a spring being cleared: its energy is in dt)
  KOKKOS_INLINE_FUNCTION void add(const PairTerms& p) {
    if constexpr (Cumulative) {
      double v[tally::n_cumulative];
      cumulative_terms(p, v);
      for (int k = 0; k < tally::n_cumulative; ++k) c[k] += v[k];
    }
    if constexpr (Instant) {
      pxx += p.dx * p.fx;
      pxy += p.dx * p.fy;
      pyx += p.dy * p.fx;
      pyy += p.dy * p.fy;
      en += p.en;
      et += p.et;
      nct += p.touching ? 1.0 : 0.0;
      nsl += p.sliding ? 1.0 : 0.0;
    }
  }

  // to the owner's rows: the cumulative ones added, the instant ones set
  template <class Cum, class Ins>
  KOKKOS_INLINE_FUNCTION void write(int i, const Cum& cum, const Ins& ins) const {
    if constexpr (Cumulative) {
      for (int k = 0; k < tally::n_cumulative; ++k) cum(i, k) += c[k];
    }
    write_instant(i, ins);
  }
  template <class Ins>
  KOKKOS_INLINE_FUNCTION void write_instant(int i, const Ins& ins) const {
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
    const double reach = law.reach(in.ri, in.rj);  // (beyond it with no spring: exact zeros)
    if (in.dx * in.dx + in.dy * in.dy >= reach * reach && in.sx == 0.0 && in.sy == 0.0) return false;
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
          tally.add(PairTerms::of(in, c, ctx.dgamma));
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

// newton, per stripe: (a) the law on every owner slot of the stripe in one SIMD loop (no branch:
// separated pairs give zeros, physics/contact_law.hpp), its values left in the slot scratch
// (NeighborList::slot_out); (b) in stripe order, each owner's sums and its partners' shares (the
// partner's force straight into its row: Newton's third law) and the springs stored back. The
// cumulative tallies are not kept per owner here: (b) sums them over the stripe's slots in slot
// order into NeighborList::stripe_tally, and newton_forces adds the stripes, in stripe order, to
// System::pair_cumulative (no per-particle rows to read and write at every slot).
template <class ExecSpace, bool Cumulative, bool Instant>
struct NewtonStripes {
  using sys_t = System<ExecSpace>;
  typename sys_t::template view<double*> fx, fy, tq;
  typename sys_t::template view<double**> ins;
  Kokkos::View<int*, typename ExecSpace::memory_space> order, offset, begin;
  const double *x, *y, *vx, *vy, *w;  // the state
  const int *si, *sj;                     // the flat owner slots
  const double *sri, *srj;                // and their radii
  double *ssx, *ssy;                      // the flat slots' springs (NeighborList::slot_sx)
  double* out[slot::count];               // the slot scratch, one column per value
  double* stripe_tally;                   // (stripes, tally::n_cumulative), row-major
  Box box;
  ContactLaw law;
  double dt, dgamma;
  int colour, block_slots;

  NewtonStripes(const sys_t& sys, const NeighborList<ExecSpace>& l, const Box& b, const ContactLaw& cl,
                const ForceOptions& opt, int c)
      : fx(sys.fx), fy(sys.fy), tq(sys.torque), ins(sys.instant), order(l.stripe_order),
        offset(l.stripe_offset), begin(l.owned_begin), x(sys.x.data()), y(sys.y.data()), vx(sys.vx.data()),
        vy(sys.vy.data()), w(sys.omega.data()), si(l.slot_i.data()), sj(l.slot_j.data()),
        sri(l.slot_ri.data()), srj(l.slot_rj.data()), ssx(l.slot_sx.data()),
        ssy(l.slot_sy.data()), stripe_tally(l.stripe_tally.data()), box(b), law(cl), dt(opt.dt),
        dgamma(opt.dgamma), colour(c), block_slots(l.block_slots) {
    for (int v = 0; v < slot::count; ++v) out[v] = &l.slot_out(0, v);
  }

  // stripe 2 h + colour, a block at a time (the particles whose slots begin within slot_block
  // slots of the block's first: long vector loops, few scalar remainders), in its scratch rows
  void operator()(const int h) const {
    const int s = 2 * h + colour;
    const int p0 = offset(s), p1 = offset(s + 1);
    const int row0 = h * block_slots;  // slot begin(pb) + r's values in scratch row row0 + r
    double acc[tally::n_cumulative] = {};  // the stripe's cumulative tallies, in slot order
    for (int pb = p0; pb < p1;) {
      const int limit = begin(pb) + NeighborList<ExecSpace>::slot_block;
      int pe = pb + 1;
      while (pe < p1 && begin(pe) < limit) ++pe;
      evaluate(begin(pb), begin(pe), row0);
      if constexpr (Instant) sum(pb, pe, row0, acc);  // (every particle's instant rows are set)
      else sum_flat(begin(pb), begin(pe), row0, acc);
      pb = pe;
    }
    if constexpr (Cumulative) {
      for (int k = 0; k < tally::n_cumulative; ++k) stripe_tally[s * tally::n_cumulative + k] = acc[k];
    }
  }

  // The stripes' cumulative tallies of this step, in stripe order, added to the system's (after
  // both colours; one thread).
  static void add_stripe_tallies(const double* stripe_tally, int stripes, double* pair_cumulative) {
    double step[tally::n_cumulative] = {};
    for (int s = 0; s < stripes; ++s)
      for (int k = 0; k < tally::n_cumulative; ++k) step[k] += stripe_tally[s * tally::n_cumulative + k];
    for (int k = 0; k < tally::n_cumulative; ++k) pair_cumulative[k] += step[k];
  }

  // a slot's cumulative terms added to the stripe's
  static void add_cumulative(const PairTerms& p, double (&acc)[tally::n_cumulative]) {
    if constexpr (Cumulative) {
      double v[tally::n_cumulative];
      OwnerTallies<Cumulative, false>::cumulative_terms(p, v);
      for (int k = 0; k < tally::n_cumulative; ++k) acc[k] += v[k];
    }
  }

  // r_i - r_j (minimum image) of slot t's pair: the same arithmetic in (a) and (b)
  static void separation(const double* __restrict x_, const double* __restrict y_, int i, int j, const Box& b,
                         double& dx, double& dy) {
    dx = x_[i] - x_[j];
    dy = y_[i] - y_[j];
    b.minimum_image(dx, dy);
  }

  // (a) slots [t0, t1): the law, results to the scratch. The budget's columns are written on
  // every step: without them g++ 12 does not vectorize the loop (the law's sliding selects become
  // branches once their other uses are dead; measured 2.3x slower).
  void evaluate(const int t0, const int t1, const int row0) const {
    // locals, so that the loop's stores cannot be taken to change them
    const double *__restrict x_ = x, *__restrict y_ = y, *__restrict vx_ = vx, *__restrict vy_ = vy;
    const double *__restrict w_ = w, *__restrict ri_ = sri, *__restrict rj_ = srj;
    const int *__restrict si_ = si, *__restrict sj_ = sj;
    double *__restrict ssx_ = ssx, *__restrict ssy_ = ssy;  // (read and written in place)
    double *__restrict ofx = out[slot::fx] + row0, *__restrict ofy = out[slot::fy] + row0;
    double *__restrict oti = out[slot::ti] + row0, *__restrict otj = out[slot::tj] + row0;
    double *__restrict owork = out[slot::work] + row0, *__restrict odn = out[slot::diss_normal] + row0;
    double *__restrict odt = out[slot::diss_tangential] + row0, *__restrict ods = out[slot::diss_sliding] + row0;
    double *__restrict oen = out[slot::elastic_normal] + row0, *__restrict oet = out[slot::elastic_tangential] + row0;
    double *__restrict oflags = out[slot::flags] + row0;
    const Box b = box;
    const ContactLaw cl = law;
    const double dt_ = dt, dgamma_ = dgamma;
#pragma omp simd
    for (int t = t0; t < t1; ++t) {
      const int i = si_[t], j = sj_[t];
      ContactInput in;
      separation(x_, y_, i, j, b, in.dx, in.dy);
      in.ri = ri_[t];  // (0.5 d_i, 0.5 d_j: neighbor_list.hpp)
      in.rj = rj_[t];
      in.sx = ssx_[t];
      in.sy = ssy_[t];
      in.dvx = (vx_[i] - vx_[j]) + b.rate * in.dy;
      in.dvy = vy_[i] - vy_[j];
      in.wi = w_[i];
      in.wj = w_[j];
      const ContactOutput c = cl.evaluate(in, dt_);
      const PairTerms p = PairTerms::of(in, c, dgamma_);
      ssx_[t] = c.sx;
      ssy_[t] = c.sy;
      ofx[t - t0] = c.fx;
      ofy[t - t0] = c.fy;
      oti[t - t0] = c.ti;
      otj[t - t0] = c.tj;
      owork[t - t0] = p.work;
      odn[t - t0] = p.dn;
      odt[t - t0] = p.dt;
      ods[t - t0] = p.ds;
      if constexpr (Instant) {
        oen[t - t0] = c.elastic_normal;
        oet[t - t0] = c.elastic_tangential;
        oflags[t - t0] = (c.touching ? 1.0 : 0.0) + (c.sliding ? 2.0 : 0.0);
      }
    }
  }

  // (b) particles [p0, p1) of the stripe order: the sums
  void sum(const int p0, const int p1, const int row0, double (&acc)[tally::n_cumulative]) const {
    const int shift = row0 - begin(p0);
    for (int p = p0; p < p1; ++p) {
      const int i = order(p);
      double f_x = 0.0, f_y = 0.0, t = 0.0;
      OwnerTallies<false, Instant> tally;
      for (int u = begin(p); u < begin(p + 1); ++u) {
        const int j = sj[u], r = u + shift;
        f_x += out[slot::fx][r];
        f_y += out[slot::fy][r];
        t += out[slot::ti][r];
        fx(j) -= out[slot::fx][r];
        fy(j) -= out[slot::fy][r];
        tq(j) += out[slot::tj][r];
        const PairTerms pt = terms(i, j, r);
        if constexpr (Instant) tally.add(pt);
        add_cumulative(pt, acc);
      }
      fx(i) += f_x;
      fy(i) += f_y;
      tq(i) += t;
      tally.write_instant(i, ins);  // (the cumulative ones go to the stripe's sums)
    }
  }

  // (b) without the instant tallies: the block's slots in one flat loop with no branch (a
  // particle's varying slot count made the inner loop's exit mispredict once per particle). At a
  // particle's first slot its row's values are read (no slot of it writes them: its partners are
  // others) and its own sums restart; every slot stores row + sum, the last store holding the
  // particle's whole sum: the same additions in the same order as `sum`. A particle without a
  // slot is not visited: adding its +0 sums would change no bit (forces and tallies start at +0
  // and only add, so none is -0).
  void sum_flat(const int t0, const int t1, const int row0, double (&acc)[tally::n_cumulative]) const {
    const int *__restrict si_ = si, *__restrict sj_ = sj;
    double *__restrict fx_ = fx.data(), *__restrict fy_ = fy.data(), *__restrict tq_ = tq.data();
    const double *__restrict ofx = out[slot::fx] + row0, *__restrict ofy = out[slot::fy] + row0;
    const double *__restrict oti = out[slot::ti] + row0, *__restrict otj = out[slot::tj] + row0;
    double base_x = 0.0, base_y = 0.0, base_t = 0.0, sum_x = 0.0, sum_y = 0.0, sum_t = 0.0;
    int prev = -1;
    for (int u = t0; u < t1; ++u) {
      const int i = si_[u], j = sj_[u], r = u - t0;
      const bool first = i != prev;
      prev = i;
      const double fxi = fx_[i], fyi = fy_[i], tqi = tq_[i];
      base_x = first ? fxi : base_x;
      base_y = first ? fyi : base_y;
      base_t = first ? tqi : base_t;
      sum_x = (first ? 0.0 : sum_x) + ofx[r];
      sum_y = (first ? 0.0 : sum_y) + ofy[r];
      sum_t = (first ? 0.0 : sum_t) + oti[r];
      fx_[i] = base_x + sum_x;
      fy_[i] = base_y + sum_y;
      tq_[i] = base_t + sum_t;
      fx_[j] -= ofx[r];
      fy_[j] -= ofy[r];
      tq_[j] += otj[r];
      add_cumulative(budget_terms(row0 + r), acc);
    }
  }

  // scratch row u's budget terms (the rest zero)
  PairTerms budget_terms(int u) const {
    PairTerms p{};
    p.work = out[slot::work][u];
    p.dn = out[slot::diss_normal][u];
    p.dt = out[slot::diss_tangential][u];
    p.ds = out[slot::diss_sliding][u];
    return p;
  }

  // a pair's PairTerms, from its scratch row u (and, for the instant tallies, its separation)
  PairTerms terms(int i, int j, int u) const {
    PairTerms p = budget_terms(u);
    if constexpr (Instant) separation(x, y, i, j, box, p.dx, p.dy);
    p.fx = out[slot::fx][u];
    p.fy = out[slot::fy][u];
    if constexpr (Instant) {
      p.en = out[slot::elastic_normal][u];
      p.et = out[slot::elastic_tangential][u];
      const double flags = out[slot::flags][u];
      p.touching = flags == 1.0 || flags == 3.0;
      p.sliding = flags >= 2.0;
    }
    return p;
  }
};

// newton in one parallel region: a team of every host thread clears F and T, then runs the
// stripes of colour 0, then those of colour 1, then (one thread) adds the stripes' budget tallies
// to the system's and (all) run the tail, with team barriers between (one fork/join per call
// instead of four). A stripe's work does not depend on the thread
// that runs it, so the bits do not either.
template <class ExecSpace, bool Cumulative, bool Instant, class Tail>
void newton_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                   const ContactLaw& law, const ForceOptions& opt, const Tail& tail) {
  using Team = Kokkos::TeamPolicy<ExecSpace>;
  const NewtonStripes<ExecSpace, Cumulative, Instant> c0(sys, list, box, law, opt, 0), c1(sys, list, box, law, opt, 1);
  double *fx = sys.fx.data(), *fy = sys.fy.data(), *tq = sys.torque.data(), *pair_cumulative = sys.pair_cumulative.data();
  const double* stripe_tally = list.stripe_tally.data();
  const int n = sys.n, stripes = list.stripes, pairs = stripes / 2;
  const auto region = [=](const typename Team::member_type& team) {
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, n), [&](const int i) {
      fx[i] = 0.0;
      fy[i] = 0.0;
      tq[i] = 0.0;
    });
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, pairs), [&](const int h) { c0(h); });
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, pairs), [&](const int h) { c1(h); });
    if (!Cumulative && tail.chunks() == 0) return;
    team.team_barrier();
    if (Cumulative && team.team_rank() == 0)
      NewtonStripes<ExecSpace, Cumulative, Instant>::add_stripe_tallies(stripe_tally, stripes, pair_cumulative);
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, tail.chunks()), [&](const int c) { tail.chunk(c); });
  };
  const int most = Team(1, 1).team_size_max(region, Kokkos::ParallelForTag());
  const int threads = ExecSpace().concurrency() < most ? ExecSpace().concurrency() : most;
  Kokkos::parallel_for("sheardem::Force::newton", Team(1, threads), region);
}

template <class ExecSpace, bool Cumulative, bool Instant, class Tail>
void compute_forces_as(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                       const ContactLaw& law, const ForceOptions& opt, ForceKernel kernel, const Tail& tail) {
  // newton is a host shape (a work item per stripe, a host SIMD loop); elsewhere gather
  constexpr bool host = std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value;
  if constexpr (host) {
    if (kernel == ForceKernel::newton && list.stripes >= 2) {
      if (!list.slots) throw std::logic_error("sheardem: the newton kernel needs a list built with slots");
      list.slots_current();
      newton_forces<ExecSpace, Cumulative, Instant>(sys, list, box, law, opt, tail);
      list.slots_written();
      return;
    }
  }
  list.rows_current();
  compute_pair_forces<ExecSpace, Cumulative, Instant>(sys, list, box, law, opt);
  list.rows_written();
  gather_pair_forces(sys, list);
  tail.launch();
}

// F, torques and the asked tallies of the current state; the springs advance by opt.dt. Then the
// tail (NoTail above), if one is given.
template <class ExecSpace, class Tail = NoTail>
void compute_forces(const System<ExecSpace>& sys, const NeighborList<ExecSpace>& list, const Box& box,
                    const ContactLaw& law, const ForceOptions& opt,
                    ForceKernel kernel = default_force_kernel<ExecSpace>(), const Tail& tail = Tail{}) {
  if (opt.cumulative) {
    if (opt.instant) compute_forces_as<ExecSpace, true, true>(sys, list, box, law, opt, kernel, tail);
    else compute_forces_as<ExecSpace, true, false>(sys, list, box, law, opt, kernel, tail);
  } else {
    if (opt.instant) compute_forces_as<ExecSpace, false, true>(sys, list, box, law, opt, kernel, tail);
    else compute_forces_as<ExecSpace, false, false>(sys, list, box, law, opt, kernel, tail);
  }
}

}  // namespace sheardem
