// The per-pair output table: the one list of what a contact law gives for one pair, each with its
// role. The law's output struct (ContactOutput, physics/contact_law.hpp), the newton kernel's
// scratch columns and the pair tallies of both force shapes (kernels/pair_tallies.hpp) derive from
// it, so a new per-pair output is one row here (and, if tallied, its tally:: slot in
// system/fields.hpp, a Totals member and a time-series row). No Kokkos in this header.
#pragma once
#include "system/fields.hpp"

// X(member, type, role, tally slot)
//   force     on i, and minus it on j (Newton's third law); summed by the kernels
//   torque    ti on i, tj on j (the same sign); summed by the kernels
//   spring    the tangential spring after this step, stored back in the pair's slot
//   state     for tests and diagnostics; no kernel reads it
//   budget    a tally::Cumulative slot, added at the owner at every step that keeps the energy
//             budget (output.energy_budget)
//   instant   a tally::Instant slot, summed at the owner on output steps (a bool counts 1)
// The tally slot of the other roles is `none`. Comments in this table must be /* */.
#define SHEARDEM_PAIR_OUTPUTS(X)                                                          \
  /*  member              type    role     tally slot */                                  \
  X(fx,                 double, force,   none)                                            \
  X(fy,                 double, force,   none)                                            \
  X(ti,                 double, torque,  none)                                            \
  X(tj,                 double, torque,  none)                                            \
  X(sx,                 double, spring,  none)                                            \
  X(sy,                 double, spring,  none)                                            \
  X(fn,                 double, state,   none)   /* normal force (signed, + = repulsive) */ \
  X(xi,                 double, state,   none)   /* overlap */                            \
  X(vn,                 double, state,   none)   /* normal relative velocity */           \
  X(diss_normal,        double, budget,  diss_normal)   /* dissipated this step: dashpot */ \
  X(diss_tangential,    double, budget,  diss_tangential) /* tangential (sliding too) */  \
  X(diss_sliding,       double, budget,  diss_sliding)    /* of which on a sliding step */ \
  X(elastic_normal,     double, instant, elastic_normal)  /* the springs' energies now */ \
  X(elastic_tangential, double, instant, elastic_tangential)                             \
  X(touching,           bool,   instant, contacts)                                       \
  X(sliding,            bool,   instant, sliding)        /* on the Coulomb cap */

// SHEARDEM_PAIR_IF_BUDGET_<role>(text), SHEARDEM_PAIR_IF_INSTANT_<role>(text): text for that role.
#define SHEARDEM_PAIR_IF_BUDGET_budget(...) __VA_ARGS__
#define SHEARDEM_PAIR_IF_BUDGET_instant(...)
#define SHEARDEM_PAIR_IF_BUDGET_force(...)
#define SHEARDEM_PAIR_IF_BUDGET_torque(...)
#define SHEARDEM_PAIR_IF_BUDGET_spring(...)
#define SHEARDEM_PAIR_IF_BUDGET_state(...)
#define SHEARDEM_PAIR_IF_INSTANT_instant(...) __VA_ARGS__
#define SHEARDEM_PAIR_IF_INSTANT_budget(...)
#define SHEARDEM_PAIR_IF_INSTANT_force(...)
#define SHEARDEM_PAIR_IF_INSTANT_torque(...)
#define SHEARDEM_PAIR_IF_INSTANT_spring(...)
#define SHEARDEM_PAIR_IF_INSTANT_state(...)

namespace sheardem::pair_output {

// Every tally slot has exactly one source: the budget rows and the kernel's shear work (of the
// pair's dgamma dy f_x, kernels/pair_tallies.hpp) fill tally::Cumulative; the instant rows and the
// kernel's virial (r_a f_b, four slots) fill tally::Instant.
#define SHEARDEM_PAIR_BUDGET_SLOT(m, t, role, slot) SHEARDEM_PAIR_IF_BUDGET_##role(tally::slot, )
#define SHEARDEM_PAIR_INSTANT_SLOT(m, t, role, slot) SHEARDEM_PAIR_IF_INSTANT_##role(tally::slot, )
constexpr int budget_sources[] = {SHEARDEM_PAIR_OUTPUTS(SHEARDEM_PAIR_BUDGET_SLOT) tally::shear_work};
constexpr int instant_sources[] = {SHEARDEM_PAIR_OUTPUTS(SHEARDEM_PAIR_INSTANT_SLOT) tally::pxx, tally::pxy,
                                   tally::pyx, tally::pyy};
#undef SHEARDEM_PAIR_BUDGET_SLOT
#undef SHEARDEM_PAIR_INSTANT_SLOT

template <int N>
constexpr bool each_slot_once(const int (&sources)[N], int slots) {
  if (N != slots) return false;
  for (int k = 0; k < slots; ++k) {
    int uses = 0;
    for (int q = 0; q < N; ++q) uses += sources[q] == k ? 1 : 0;
    if (uses != 1) return false;
  }
  return true;
}
static_assert(each_slot_once(budget_sources, tally::n_cumulative), "each tally::Cumulative slot needs one pair output");
static_assert(each_slot_once(instant_sources, tally::n_instant), "each tally::Instant slot needs one pair output");

}  // namespace sheardem::pair_output
