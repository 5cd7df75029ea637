// The newton shape of the force kernels (kernels/forces.hpp; host backends): Newton's third law in
// one pass over the host pair plan's stripes of cell rows (pair_plan.hpp): a particle adds its share
// straight into its partner's force. Stripes of one colour never write the same particle, so the
// colours run one after the other and the stripes of a colour in parallel; every force is summed
// in the same order (colour, stripe, place in the stripe) whatever the thread count. No shares, no
// second pass.
#pragma once
#include "kernels/force_options.hpp"
#include "kernels/host/pair_plan.hpp"
#include "kernels/pair_tallies.hpp"

namespace sheardem {

// newton, per stripe: (a) the law on every owner slot of the stripe in one SIMD loop (no branch:
// separated pairs give zeros, physics/contact_law.hpp), its values left in the slot scratch
// (HostPairPlan::slot_out); (b) in stripe order, each owner's sums and its partners' shares (the
// partner's force straight into its row: Newton's third law) and the springs stored back. The
// cumulative tallies are not added per owner here: (b) sums them over the stripe's slots in slot
// order and the stripe adds that sum to the cumulative row of its first particle (System::
// cumulative, their one home on both shapes: its sum over the particles is the sum over the pairs;
// no per-particle rows to read and write at every slot).
template <class ExecSpace, class Law, bool Cumulative, bool Instant>
struct NewtonStripes {
  using sys_t = System<ExecSpace>;
  typename sys_t::template view<double*> fx, fy, tq;
  typename sys_t::template view<double**> ins;
  Kokkos::View<int*, typename ExecSpace::memory_space> order, offset, begin;
  const double *x, *y, *vx, *vy, *w;  // the state
  const int *si, *sj;                     // the flat owner slots
  const double *sri, *srj;                // and their radii
  double *ssx, *ssy;                      // the flat slots' springs (the springs' stream)
  double* out[slot::count];               // the slot scratch, one column per value
  typename sys_t::template view<double**> cum;  // the cumulative tallies' rows
  Box box;
  Law law;
  double dt, dgamma;
  int colour, block_slots;

  NewtonStripes(const sys_t& sys, const HostPairPlan<ExecSpace>& l, const typename PairSprings<ExecSpace>::Stream& s,
                const Box& b, const Law& cl, const ForceOptions& opt, int c)
      : fx(sys.fx), fy(sys.fy), tq(sys.torque), ins(sys.instant), order(l.stripe_order),
        offset(l.stripe_offset), begin(l.owned_begin), x(sys.x.data()), y(sys.y.data()), vx(sys.vx.data()),
        vy(sys.vy.data()), w(sys.omega.data()), si(l.slot_i.data()), sj(l.slot_j.data()),
        sri(l.slot_ri.data()), srj(l.slot_rj.data()), ssx(s.x.data()),
        ssy(s.y.data()), cum(sys.cumulative), box(b), law(cl), dt(opt.dt),
        dgamma(opt.dgamma), colour(c), block_slots(l.block_slots) {
    for (int v = 0; v < slot::count; ++v) out[v] = &l.slot_out(0, v);
  }

  // stripe 2 h + colour, a block at a time (the particles whose slots begin within slot_block
  // slots of the block's first: long vector loops, few scalar remainders), in its scratch rows
  void operator()(const int h) const {
    const int s = 2 * h + colour;
    const int p0 = offset(s), p1 = offset(s + 1);
    const int row0 = h * block_slots;  // slot begin(pb) + r's values in scratch row row0 + r
    double acc[tally::n_cumulative] = {};  // the stripe's cumulative tallies, in slot order (the
                                           // near selection leaves out exact zeros only: no bit moves)
    for (int pb = p0; pb < p1;) {
      const int limit = begin(pb) + HostPairPlan<ExecSpace>::slot_block;
      int pe = pb + 1;
      while (pe < p1 && begin(pe) < limit) ++pe;
      evaluate(begin(pb), begin(pe), row0);
      if constexpr (Instant) sum(pb, pe, row0, acc);  // (every particle's instant rows are set)
      else sum_flat(begin(pb), begin(pe), row0, acc);
      pb = pe;
    }
    if constexpr (Cumulative) {  // (no other stripe writes this stripe's particles' rows)
      if (p1 > p0)
        for (int k = 0; k < tally::n_cumulative; ++k) cum(order(p0), k) += acc[k];
    }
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

  // The law of one pair from scalars (the loop below holds no ContactInput of its own: a struct
  // in the body of an omp simd loop is kept in memory, one per lane, and g++ 12 then gives up on
  // the loop where the law leaves some of its members unread)
  static ContactOutput law_of(const Law& cl, double dx, double dy, double ri, double rj, double dvx, double dvy,
                              double wi, double wj, double sx, double sy, double dt_) {
    return cl.evaluate(ContactInput{dx, dy, ri, rj, dvx, dvy, wi, wj, sx, sy}, dt_);
  }

  // What the scene models (physics/contact_law.hpp, Modelled): springs read and written, torques
  // stored and summed.
  static constexpr bool springs = Models<Law>::springs, torques = Models<Law>::torques;

  // (a) slots [t0, t1): the law, results to the scratch (the columns of the table's tallied rows:
  // pair_tallies.hpp); the budget's only on the steps that keep it (Cumulative), the springs and
  // torques only where the scene has them.
  void evaluate(const int t0, const int t1, const int row0) const {
    // locals, so that the loop's stores cannot be taken to change them
    const double *__restrict x_ = x, *__restrict y_ = y, *__restrict vx_ = vx, *__restrict vy_ = vy;
    const double *__restrict w_ = w, *__restrict ri_ = sri, *__restrict rj_ = srj;
    const int *__restrict si_ = si, *__restrict sj_ = sj;
    [[maybe_unused]] double *__restrict ssx_ = ssx, *__restrict ssy_ = ssy;  // (read and written in place)
    double *__restrict ofx = out[slot::fx] + row0, *__restrict ofy = out[slot::fy] + row0;
    [[maybe_unused]] double *__restrict oti = out[slot::ti] + row0, *__restrict otj = out[slot::tj] + row0;
    [[maybe_unused]] double *__restrict owork = out[slot::work] + row0;
#define SHEARDEM_COLUMN(member) [[maybe_unused]] double* __restrict o_##member = out[slot::member] + row0;
#define SHEARDEM_BUDGET_COLUMN(member, type, role, tally) SHEARDEM_PAIR_IF_BUDGET_##role(SHEARDEM_COLUMN(member))
#define SHEARDEM_INSTANT_COLUMN(member, type, role, tally) SHEARDEM_PAIR_IF_INSTANT_##role(SHEARDEM_COLUMN(member))
    SHEARDEM_PAIR_OUTPUTS(SHEARDEM_BUDGET_COLUMN)
    SHEARDEM_PAIR_OUTPUTS(SHEARDEM_INSTANT_COLUMN)
#undef SHEARDEM_BUDGET_COLUMN
#undef SHEARDEM_INSTANT_COLUMN
#undef SHEARDEM_COLUMN
    const Box b = box;
    const Law cl = law;
    const double dt_ = dt, dgamma_ = dgamma;
#pragma omp simd
    for (int t = t0; t < t1; ++t) {
      const int i = si_[t], j = sj_[t];
      double dx, dy;
      separation(x_, y_, i, j, b, dx, dy);
      const double sx = springs ? ssx_[t] : 0.0, sy = springs ? ssy_[t] : 0.0;
      // (radii 0.5 d_i, 0.5 d_j: pair_plan.hpp)
      const ContactOutput c = law_of(cl, dx, dy, ri_[t], rj_[t], (vx_[i] - vx_[j]) + b.rate * dy, vy_[i] - vy_[j],
                                     w_[i], w_[j], sx, sy, dt_);
      if constexpr (springs) {
        ssx_[t] = c.sx;
        ssy_[t] = c.sy;
      }
      ofx[t - t0] = c.fx;
      ofy[t - t0] = c.fy;
      oti[t - t0] = c.ti;  // (stored even where no torques are summed: without these uses of the
      otj[t - t0] = c.tj;  //  capped tangential force g++ 12 makes the sliding selects branches)
      if constexpr (Cumulative) {
        owork[t - t0] = PairTerms::shear_work(dgamma_, dy, c.fx);
#define SHEARDEM_STORE_BUDGET(member, type, role, tally) SHEARDEM_PAIR_IF_BUDGET_##role(o_##member[t - t0] = c.member;)
        SHEARDEM_PAIR_OUTPUTS(SHEARDEM_STORE_BUDGET)
#undef SHEARDEM_STORE_BUDGET
      }
      if constexpr (Instant) {
#define SHEARDEM_STORE_INSTANT(member, type, role, tally) \
  SHEARDEM_PAIR_IF_INSTANT_##role(o_##member[t - t0] = tally_value(c.member);)
        SHEARDEM_PAIR_OUTPUTS(SHEARDEM_STORE_INSTANT)
#undef SHEARDEM_STORE_INSTANT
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
        fx(j) -= out[slot::fx][r];
        fy(j) -= out[slot::fy][r];
        if constexpr (torques) {
          t += out[slot::ti][r];
          tq(j) += out[slot::tj][r];
        }
        const PairTerms pt = terms(i, j, r);
        if constexpr (Instant) tally.add(pt);
        add_cumulative(pt, acc);
      }
      fx(i) += f_x;
      fy(i) += f_y;
      if constexpr (torques) tq(i) += t;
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
    double *__restrict fx_ = fx.data(), *__restrict fy_ = fy.data();
    [[maybe_unused]] double* __restrict tq_ = tq.data();
    const double *__restrict ofx = out[slot::fx] + row0, *__restrict ofy = out[slot::fy] + row0;
    [[maybe_unused]] const double *__restrict oti = out[slot::ti] + row0, *__restrict otj = out[slot::tj] + row0;
    double base_x = 0.0, base_y = 0.0, sum_x = 0.0, sum_y = 0.0;
    [[maybe_unused]] double base_t = 0.0, sum_t = 0.0;
    int prev = -1;
    for (int u = t0; u < t1; ++u) {
      const int i = si_[u], j = sj_[u], r = u - t0;
      const bool first = i != prev;
      prev = i;
      const double fxi = fx_[i], fyi = fy_[i];
      base_x = first ? fxi : base_x;
      base_y = first ? fyi : base_y;
      sum_x = (first ? 0.0 : sum_x) + ofx[r];
      sum_y = (first ? 0.0 : sum_y) + ofy[r];
      fx_[i] = base_x + sum_x;
      fy_[i] = base_y + sum_y;
      fx_[j] -= ofx[r];
      fy_[j] -= ofy[r];
      if constexpr (torques) {
        const double tqi = tq_[i];
        base_t = first ? tqi : base_t;
        sum_t = (first ? 0.0 : sum_t) + oti[r];
        tq_[i] = base_t + sum_t;
        tq_[j] += otj[r];
      }
      if constexpr (Cumulative) add_cumulative(budget_terms(row0 + r), acc);
    }
  }

  // scratch row u's budget terms (the rest zero; all zero on a step without the budget)
  PairTerms budget_terms(int u) const {
    PairTerms p{};
    if constexpr (Cumulative) {
      p.work = out[slot::work][u];
#define SHEARDEM_LOAD_BUDGET(member, type, role, tally) SHEARDEM_PAIR_IF_BUDGET_##role(p.c.member = out[slot::member][u];)
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_LOAD_BUDGET)
#undef SHEARDEM_LOAD_BUDGET
    }
    return p;
  }

  // a pair's PairTerms, from its scratch row u (and, for the instant tallies, its separation)
  PairTerms terms(int i, int j, int u) const {
    PairTerms p = budget_terms(u);
    if constexpr (Instant) separation(x, y, i, j, box, p.dx, p.dy);
    p.c.fx = out[slot::fx][u];
    p.c.fy = out[slot::fy][u];
    if constexpr (Instant) {
#define SHEARDEM_LOAD_INSTANT(member, type, role, tally) \
  SHEARDEM_PAIR_IF_INSTANT_##role(p.c.member = from_column<type>(out[slot::member][u]);)
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_LOAD_INSTANT)
#undef SHEARDEM_LOAD_INSTANT
    }
    return p;
  }
};

// newton in one parallel region: a team of every host thread clears F and T, then runs the
// stripes of colour 0, then those of colour 1, then the tail, with team barriers between (one
// fork/join per call instead of three). A stripe's work does not depend on the thread
// that runs it, so the bits do not either.
template <class ExecSpace, class Law, bool Cumulative, bool Instant, class Tail>
void newton_forces(const System<ExecSpace>& sys, const HostPairPlan<ExecSpace>& plan,
                   const typename PairSprings<ExecSpace>::Stream& springs, const Box& box, const Law& law,
                   const ForceOptions& opt, const Tail& tail) {
  using Team = Kokkos::TeamPolicy<ExecSpace>;
  using Stripes = NewtonStripes<ExecSpace, Law, Cumulative, Instant>;
  const Stripes c0(sys, plan, springs, box, law, opt, 0), c1(sys, plan, springs, box, law, opt, 1);
  double *fx = sys.fx.data(), *fy = sys.fy.data(), *tq = sys.torque.data();
  const int n = sys.n, pairs = plan.stripes / 2;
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
    if (tail.chunks() == 0) return;
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, tail.chunks()), [&](const int c) { tail.chunk(c); });
  };
  const int most = Team(1, 1).team_size_max(region, Kokkos::ParallelForTag());
  const int threads = ExecSpace().concurrency() < most ? ExecSpace().concurrency() : most;
  Kokkos::parallel_for("sheardem::Force::newton", Team(1, threads), region);
}

}  // namespace sheardem
