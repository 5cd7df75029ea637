// The stability watchdog: at each time-series row (never inside a step) the run's health is read
// from the row's own columns (stages/timeseries_row.hpp) and one overlap reduction, and a value
// past a bound that no physical run of this model reaches stops the run with a SimulationError
// (exit 3) naming the quantity, the value, the bound, the step, the strain and what to change.
// A non-finite position stops the step itself (Simulation::step); this catches the runs that stay
// finite while going wrong (issue 26: T = 5.9e20, p / k_n = 2e21 at exit 0).
//
// The bounds, and why each is safe (the reproduction runs of out/reproduction, 36 time series at
// phi 0.70-0.84, rate 2.5e-5..2.5e-3, dt 4e-3..0.1, N 512..131072, strain 2, reach at most
// |residual| / budget 8.2e-3, T / (k_n d_small^2) 7.8e-4, p / k_n 0.031; docs/deck.md):
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "physics/hertz_parameters.hpp"
#include "stages/simulation.hpp"
#include "stages/timeseries_row.hpp"

namespace sheardem {
namespace watchdog {

// |energy residual| / budget, budget = |shear work| + the start's kinetic + elastic energy + a
// floor of kEnergyFloor k_n d_small^2 per particle (so that the first rows, where the work is ~0,
// compare the bookkeeping error with the energy present, not with nothing). The residual is the
// integrator's bookkeeping error, ~4e-2 dt of the work (docs/performance.md, dt study), so 5-7 %
// at the largest accepted dt; 0.25 is 30x the reproduction runs' largest and 3.5x that. A blow-up
// is -840 % or -43 % of the work (issue 26).
constexpr double kResidualBound = 0.25;
constexpr double kEnergyFloor = 1e-4;

// The largest overlap / d_small. The linear spring stands for the elastic contact of two nearly
// rigid disks only at small overlaps; a pair overlapping by half the smaller diameter is a contact
// that the spring no longer describes (the reproduction runs' p / k_n <= 0.031 means mean overlaps
// of ~1 % of d). A start left beyond it by the deck (relax_steps = 0) raises the bound to the
// start's largest overlap: the dynamics, not the deck, must make a stop.
// The Hertz law's dt_max holds up to this overlap (physics/hertz_parameters.hpp: the same constant).
constexpr double kOverlapBound = kLargestOverlap;

// The granular temperature / (k_n d_small^2). A pair meeting at T has a relative kinetic energy of
// ~T, which a spring of k_n stores at an overlap of ~sqrt(2 T / k_n): at T = k_n d_small^2 the
// typical collision already passes a disk through the other. 10 is 1.3e4 x the reproduction runs'
// largest; a blow-up is T = 5.9e20 (k_n = 0.025).
constexpr double kTemperatureBound = 10.0;

// The pressure / k_n: p / k_n is the mean overlap in units of d (up to a factor of order one), so
// p = k_n means overlaps of the size of the disks. 1 is 32x the reproduction runs' largest; a
// blow-up is p / k_n = 2e21.
constexpr double kPressureBound = 1.0;

}  // namespace watchdog

// What the watchdog reads at a row.
struct Health {
  double step = 0, strain = 0;
  double residual = 0, budget = 0;   // energy residual and its scale (watchdog::kResidualBound)
  bool budget_kept = true;           // output.energy_budget (off: no residual to check)
  double overlap = 0, overlap0 = 0;  // largest overlap now and at the start of shear, in d_m
  double temperature = 0, pressure = 0;
};

// The budget context of a row at the simulation's current step (the time series' RowContext).
template <class ExecSpace>
RowContext row_context(Simulation<ExecSpace>& sim) {  // (non-const: Simulation::box())
  const Params& p = sim.params();
  const EnergyBudget& e = sim.energy();
  return RowContext{double(sim.step_count()), sim.time(), sim.strain(), sim.box().offset,
                    p.system.box_length * p.system.box_length, double(p.system.n_particles),
                    double(sim.rebuilds()), e.work, e.diss_normal, e.diss_tangential, e.diss_sliding,
                    e.kinetic0, e.elastic0};
}

// The readings of a row: T, p and the residual from the row's columns (one formula each, the
// time series'), the largest overlap from one reduction.
template <class ExecSpace>
Health read_health(const Simulation<ExecSpace>& sim, const Totals& t, const RowContext& c) {
  Health h;
  h.step = c.step;
  h.strain = c.strain;
  for (const Column& col : timeseries_table(t, c)) {
    const std::string name = col.name;
    if (name == "temperature") h.temperature = col.value;
    if (name == "pressure") h.pressure = col.value;
    if (name == "energy_residual") h.residual = col.value;
  }
  const Params& p = sim.params();
  const double floor = watchdog::kEnergyFloor * c.n * p.contact.k_n * p.system.d_small * p.system.d_small;
  h.budget = std::fabs(c.work) + c.kinetic0 + c.elastic0 + floor;
  h.budget_kept = p.output.energy_budget;
  h.overlap = sim.largest_overlap();
  h.overlap0 = sim.start_overlap();
  return h;
}

// The law: returns quietly, or throws SimulationError for the first quantity past its bound.
// (A NaN reading fails every `<=`: it stops too.)
inline void check_health(const Health& h, const Params& p) {
  const double kn = p.contact.k_n, ds = p.system.d_small;
  const std::string where = fmt::format("at step {} (strain {:.6g})", std::int64_t(h.step), h.strain);
  const std::string unstable =
      p.run.dt > p.run.dt_max
          ? fmt::format("reduce run.dt (now {:.6g}) below the stability bound dt_max = {:.6g} of the normal and "
                        "tangential springs and dashpots (docs/deck.md)",
                        p.run.dt, p.run.dt_max)
          : fmt::format("reduce run.dt (now {:.6g}, stability bound dt_max = {:.6g} of the normal and tangential "
                        "springs and dashpots, docs/deck.md), or lower shear.rate",
                        p.run.dt, p.run.dt_max);
  auto stop = [&](const std::string& what) {
    throw SimulationError(fmt::format("sheardem: watchdog: {} {}; the run stops. {}", what, where, unstable));
  };
  const double t_bound = watchdog::kTemperatureBound * kn * ds * ds;
  if (!(h.temperature <= t_bound))
    stop(fmt::format("temperature T = {:.4g} m d_m^2 / t_m^2 is above the bound {:.4g} ({} k_n d_small^2, which no "
                     "physical run reaches)",
                     h.temperature, t_bound, watchdog::kTemperatureBound));
  if (!(h.pressure <= watchdog::kPressureBound * kn))
    stop(fmt::format("pressure p / k_n = {:.4g} is above the bound {} (overlaps of the size of the disks)",
                     h.pressure / kn, watchdog::kPressureBound));
  if (h.budget_kept && !(std::fabs(h.residual) <= watchdog::kResidualBound * h.budget))
    stop(fmt::format("energy residual = {:.4g} is {:.3g} of the budget {:.4g} (shear work + start energy), above "
                     "the bound {} (the energy is not conserved: an unstable integration)",
                     h.residual, h.residual / h.budget, h.budget, watchdog::kResidualBound));
  const double o_bound = std::fmax(watchdog::kOverlapBound * ds, h.overlap0);
  if (!(h.overlap <= o_bound))
    stop(fmt::format("largest overlap = {:.4g} d_m = {:.3g} d_small is above the bound {:.4g} d_m ({} d_small{}; "
                     "disks pass through each other)",
                     h.overlap, h.overlap / ds, o_bound, watchdog::kOverlapBound,
                     o_bound > watchdog::kOverlapBound * ds ? ", raised to the start's largest overlap" : ""));
}

// The watchdog at a row: read, then check.
template <class ExecSpace>
void check_health(const Simulation<ExecSpace>& sim, const Totals& t, const RowContext& c) {
  check_health(read_health(sim, t, c), sim.params());
}

}  // namespace sheardem
