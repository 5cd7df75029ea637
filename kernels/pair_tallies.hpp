// What the force kernels do with one pair's result besides its forces: the newton kernel's scratch
// columns and the pair tallies of both shapes, derived from the pair output table
// (physics/pair_outputs.hpp: its budget and instant rows) plus the two terms of the kernel's own,
// the shear work dgamma dy f_x and the virial r_a f_b (of the geometry and the affine shift, not
// of the law).
#pragma once
#include <type_traits>

#include "core/kokkos_compat.hpp"
#include "physics/contact_law.hpp"

namespace sheardem {

// The columns of the newton kernel's slot scratch (HostPairPlan::slot_out, kernels/host/pair_plan.hpp):
// the pair's force and torques, the shear work, then one column per tallied row of the table (the
// budget's written every step, the instant ones on output steps). (The new spring goes to the
// springs' stream, kernels/pair_springs.hpp.)
namespace slot {
#define SHEARDEM_SLOT_BUDGET(member, type, role, tally) SHEARDEM_PAIR_IF_BUDGET_##role(member, )
#define SHEARDEM_SLOT_INSTANT(member, type, role, tally) SHEARDEM_PAIR_IF_INSTANT_##role(member, )
enum : int {
  fx, fy, ti, tj, work,
  SHEARDEM_PAIR_OUTPUTS(SHEARDEM_SLOT_BUDGET) SHEARDEM_PAIR_OUTPUTS(SHEARDEM_SLOT_INSTANT) count
};
#undef SHEARDEM_SLOT_BUDGET
#undef SHEARDEM_SLOT_INSTANT
}  // namespace slot

// A tallied value as the double the tallies add (a bool counts 1).
KOKKOS_INLINE_FUNCTION double tally_value(double v) { return v; }
KOKKOS_INLINE_FUNCTION double tally_value(bool b) { return b ? 1.0 : 0.0; }
// and back (a scratch column holds 0 or 1 for a bool)
template <class T>
KOKKOS_INLINE_FUNCTION T from_column(double v) {
  if constexpr (std::is_same<T, bool>::value) return v != 0.0;
  else return v;
}

// What one pair gives the tallies: the law's output (gather) or what the newton kernel's scratch
// holds of it, with the pair's separation and shear work. A separated pair gives zeros (the law's
// contract), so every term is added unconditionally (adding +-0 to a sum changes no bit of it).
struct PairTerms {
  double dx, dy;  // r_i - r_j (minimum image)
  double work;    // dgamma dy fx (shear work on the pair: subtracted)
  ContactOutput c;
  // the shear work on the pair at this step's affine shift (both shapes' one formula)
  KOKKOS_INLINE_FUNCTION static double shear_work(double dgamma, double dy, double fx) { return dgamma * dy * fx; }
  KOKKOS_INLINE_FUNCTION static PairTerms of(const ContactInput& in, const ContactOutput& c, double dgamma) {
    return PairTerms{in.dx, in.dy, shear_work(dgamma, in.dy, c.fx), c};
  }
};

// The pair tallies one owner accumulates over its slots (Cumulative / Instant are compile-time,
// so a step without tallies carries none of their arithmetic), then writes to its rows.
template <bool Cumulative, bool Instant>
struct OwnerTallies {
  double c[tally::n_cumulative] = {};  // by tally index
  double in[tally::n_instant] = {};

  // What a pair adds to its owner's cumulative tallies, by tally index (the shear work on the
  // pair is subtracted: s + (-w) is s - w, bit for bit). The one place of this mapping (the
  // newton kernel's flat sums use it too).
  KOKKOS_INLINE_FUNCTION static void cumulative_terms(const PairTerms& p, double (&v)[tally::n_cumulative]) {
    v[tally::shear_work] = -p.work;
#define SHEARDEM_TALLY_BUDGET(member, type, role, slot) SHEARDEM_PAIR_IF_BUDGET_##role(v[tally::slot] = p.c.member;)
    SHEARDEM_PAIR_OUTPUTS(SHEARDEM_TALLY_BUDGET)
#undef SHEARDEM_TALLY_BUDGET
  }

  // a slot evaluated by the law (touching, or a spring being cleared: its energy is in dt)
  KOKKOS_INLINE_FUNCTION void add(const PairTerms& p) {
    if constexpr (Cumulative) {
      double v[tally::n_cumulative];
      cumulative_terms(p, v);
      for (int k = 0; k < tally::n_cumulative; ++k) c[k] += v[k];
    }
    if constexpr (Instant) {
      in[tally::pxx] += p.dx * p.c.fx;
      in[tally::pxy] += p.dx * p.c.fy;
      in[tally::pyx] += p.dy * p.c.fx;
      in[tally::pyy] += p.dy * p.c.fy;
#define SHEARDEM_TALLY_INSTANT(member, type, role, slot) \
  SHEARDEM_PAIR_IF_INSTANT_##role(in[tally::slot] += tally_value(p.c.member);)
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_TALLY_INSTANT)
#undef SHEARDEM_TALLY_INSTANT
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
      for (int k = 0; k < tally::n_instant; ++k) ins(i, k) = in[k];
    }
  }
};

}  // namespace sheardem
