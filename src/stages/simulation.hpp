// The simulation stage: frictional disks under Lees-Edwards shear (paper, Sec. II).
// Simulation<ExecSpace> owns the System and the kernels' state; step() is the algorithm.
#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/stage_clock.hpp"
#include "deck/params.hpp"
#include "kernels/contact_history.hpp"
#include "kernels/forces.hpp"
#include "kernels/integrate.hpp"
#include "kernels/observables.hpp"
#include "kernels/relax.hpp"
#include "kernels/reorder.hpp"
#include "system/initial.hpp"

namespace sheardem {

// A run that cannot go on (non-finite state, lost particle): the message says where and why.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run's settings, resolved once from the deck; the step, the kernels' options, the list and
// the clock read them here (no second derivation of dgamma, the cutoff or the strain).
struct RunSettings {
  double dt = 0, rate = 0, dgamma = 0, skin = 0, cutoff = 0;
  bool sllod = false, rotation = true, energy_budget = true;

  static RunSettings from(const Params& p) {
    RunSettings r;
    r.dt = p.run.dt;
    r.rate = p.shear.rate;
    r.dgamma = p.shear.rate * p.run.dt;  // strain per step
    r.skin = p.run.skin;
    r.cutoff = p.system.d_large + p.run.skin;  // the list's widest pair distance
    r.sllod = p.shear.sllod;
    r.rotation = p.contact.rotation;
    r.energy_budget = p.output.energy_budget;
    return r;
  }
  double strain_at(std::int64_t step) const { return double(step) * dgamma; }  // no accumulated rounding
  IntegratorOptions integrator() const { return IntegratorOptions{dt, rate, dgamma, sllod, rotation}; }
};

// Host-side running sums of the energy budget since strain 0.
struct EnergyBudget {
  double work = 0, diss_normal = 0, diss_tangential = 0, diss_sliding = 0;
  double kinetic0 = 0, elastic0 = 0;  // at the start of shear
};

template <class ExecSpace>
class Simulation {
 public:
  using exec_space = ExecSpace;
  using host_system = System<Kokkos::DefaultHostExecutionSpace>;

  explicit Simulation(const Params& p) : p_(p), run_(RunSettings::from(p)) {
    box_.L = p.system.box_length;
    box_.rate = run_.rate;
    law_ = ContactModel::from(p.contact);
    iopt_ = run_.integrator();
    list_.skin = run_.skin;
    cells_.setup(box_.L, run_.cutoff);
    shape_list();
  }

  // Random positions (seeded, host generator), then relaxation of the overlaps.
  void initialize() {
    rng_ = Rng(p_.system.seed);
    set_particles(random_configuration(p_.system.n_particles, p_.system.d_small, p_.system.d_large, box_.L, rng_));
    relax_steps_done_ = relax();
    begin_shear();
  }

  // Particles given by the caller (tests, restart), velocities included: the fields of the
  // table marked input (restart passes checkpointed: the forces too); the others start at zero.
  // The neighbour list is built lazily (begin_shear, or the first step), so the particle order
  // stays the caller's.
  enum class Fields { input, checkpointed };
  void set_particles(const host_system& h, Fields which = Fields::input) {
    sys_.allocate(h.n);
    copy_fields(sys_, h, [which](auto f) {
      using F = decltype(f);
      return which == Fields::input ? F::input : F::checkpointed;
    });
    list_valid_ = false;
    history_loaded_ = false;
  }

  // Forces of the current state without advancing the springs (dt = 0) and the energy
  // references of the budget.
  void begin_shear() {
    if (!list_valid_) rebuild();
    forces(ForceOptions::state());
    const Totals t = reduce_totals(sys_);
    clear_cumulative(sys_);
    energy_ = EnergyBudget{};
    energy_.kinetic0 = kinetic_energy(t);
    energy_.elastic0 = t.elastic_n + t.elastic_t;
    overlap0_ = max_overlap(sys_, list_, box_);  // the watchdog's reference (stages/watchdog.hpp)
  }

  // One time step: velocity Verlet for the peculiar velocities with the affine shift.
  void step(bool tally_instant = false) {
    const double dgamma = run_.dgamma;
    Lap<ExecSpace> lap(profile_);                       // (bench only: stage times)
    box_.advance(dgamma);                               // Lees-Edwards offset at t + dt
    const DriftMaxima moved = kick_drift(sys_, box_, iopt_);  // c(t + dt/2), r(t + dt); the values read back
    if (!(moved.dr2 < 1e299)) fail("a position or velocity is not finite");
    lap(&StageTimes::integrate);
    dgamma_since_rebuild_ += dgamma;
    if (force_rebuild_ || 2.0 * std::sqrt(moved.dr2) + dgamma_since_rebuild_ * run_.cutoff > run_.skin) {
      rebuild();                                        // (charges its own stages)
      lap.reset();
    }
    if (keep_near_slots(moved)) lap.reset();
    compute_forces(sys_, list_, plan_, box_, law_,       // F(t + dt), springs, tallies, then
                   ForceOptions::step(run_.dt, dgamma, run_.energy_budget, tally_instant), kernel_,
                   SecondKick<ExecSpace>{sys_, iopt_});  // c(t + dt) (on the host in the same region)
    lap(&StageTimes::forces);
    ++step_;
    strain_ = run_.strain_at(step_);
  }

  // Rebuild the neighbour list (history saved and restored by partner id), reordering the
  // particles every run.reorder_every rebuilds.
  void rebuild() {
    Lap<ExecSpace> lap(profile_);
    if (list_valid_) history_.save(sys_, list_);
    else if (!history_loaded_) history_.allocate(sys_.n);  // no springs yet
    history_loaded_ = false;
    lap(&StageTimes::history);
    cells_.build(sys_.x, sys_.y);
    if (p_.run.reorder_every > 0 && rebuilds_ % p_.run.reorder_every == 0) {
      const auto perm = reorder_by_cell(sys_, cells_);
      history_.permute(perm);
      cells_.build(sys_.x, sys_.y);
    }
    lap(&StageTimes::binning);
    law_.visit([&](const auto& law) { list_.build(sys_, cells_, box_, law); });
    lap(&StageTimes::neighbors);
    history_.restore(sys_, list_);
    lap(&StageTimes::history);
    plan_.build(sys_, cells_, list_);  // (host newton kernel only; every owner slot: select at the next step)
    lap(&StageTimes::neighbors);
    Kokkos::deep_copy(sys_.drx, 0.0);
    Kokkos::deep_copy(sys_.dry, 0.0);
    dgamma_since_rebuild_ = 0.0;
    force_rebuild_ = false;
    list_valid_ = true;
    ++rebuilds_;
  }

  void request_rebuild() { force_rebuild_ = true; }

  // The shape of the force kernel (forces.hpp; the backend's default unless a test or the bench
  // asks for the other); a built list is rebuilt at once (springs kept) for its slots. newton is
  // a host shape: asking for it on a device backend is an error, not a silent gather.
  void use_force_kernel(ForceKernel k) {
    if (k == ForceKernel::newton && default_force_kernel<ExecSpace>() != ForceKernel::newton)
      throw std::invalid_argument("sheardem: force kernel 'newton' runs on host backends only (this one: " +
                                  std::string(ExecSpace::name()) + "); use 'gather'");
    kernel_ = k;
    shape_list();
    if (list_valid_) rebuild();
  }
  ForceKernel force_kernel() const { return kernel_; }

  // F, torques, the asked tallies and the springs advanced by opt.dt, of the current state, in
  // the given shape (the run's by default): what step() does without moving anything (tests,
  // the bench). newton needs a list built for it (use_force_kernel(newton), or
  // host_plan().wanted set before the build).
  void forces(const ForceOptions& opt) { forces(opt, kernel_); }
  void forces(const ForceOptions& opt, ForceKernel k) { compute_forces(sys_, list_, plan_, box_, law_, opt, k); }

  // Whether the force kernels leave out what the deck does not model (physics/contact_model.hpp:
  // no springs, tangential part or torques without friction, no torques without rotation; the
  // default) or compute the whole law (a test compares the bits of both).
  void cut_unmodelled(bool cut) { law_.cut = cut; }

  // The near slots' margin (kernels/host/pair_plan.hpp; newton kernel), fixed (tests).
  void fix_near_margin(double m) { plan_.fix_near_margin(m); }
  std::int64_t near_selections() const { return plan_.selections(); }

  // Stage times of the following steps go to *t (fenced); nullptr turns it off (the default).
  void set_profile(StageTimes* t) { profile_ = t; }

  // Sums over the system, nothing changed (pure).
  Totals measure() const { return reduce_totals(sys_); }

  // The sums, with the per-particle cumulative tallies moved into the energy budget (added to it
  // and zeroed): what an output row does.
  Totals record() {
    const Totals t = reduce_totals(sys_);
    energy_.work += t.work;
    energy_.diss_normal += t.diss_n;
    energy_.diss_tangential += t.diss_t;
    energy_.diss_sliding += t.diss_s;
    clear_cumulative(sys_);
    return t;
  }

  static double kinetic_energy(const Totals& t) { return 0.5 * (t.mcxx + t.mcyy + t.iww); }

  // The largest overlap of any listed pair now (one reduction: the watchdog reads it at output
  // rows only); 0 before the list is built. And the largest at the start of shear (begin_shear;
  // 0 after a restart, which does not pass there).
  double largest_overlap() const { return list_valid_ ? max_overlap(sys_, list_, box_) : 0.0; }
  double start_overlap() const { return overlap0_; }

  // accessors
  const Params& params() const { return p_; }
  System<ExecSpace>& system() { return sys_; }
  const System<ExecSpace>& system() const { return sys_; }
  NeighborList<ExecSpace>& neighbors() { return list_; }
  HostPairPlan<ExecSpace>& host_plan() { return plan_; }
  const CellList<ExecSpace>& cells() const { return cells_; }
  ContactHistory<ExecSpace>& history() { return history_; }
  Box& box() { return box_; }
  const ContactModel& law() const { return law_; }
  std::int64_t step_count() const { return step_; }
  double strain() const { return strain_; }
  double time() const { return double(step_) * run_.dt; }
  const RunSettings& settings() const { return run_; }
  std::int64_t rebuilds() const { return rebuilds_; }
  std::int64_t relax_steps_done() const { return relax_steps_done_; }
  const EnergyBudget& energy() const { return energy_; }
  EnergyBudget& energy() { return energy_; }
  Rng& rng() { return rng_; }

  // restart support
  void set_clock(std::int64_t step, std::int64_t rebuilds) {
    step_ = step;
    rebuilds_ = rebuilds;
    strain_ = run_.strain_at(step_);
  }
  void mark_history_loaded() {
    history_loaded_ = true;
    list_valid_ = false;
    force_rebuild_ = true;
  }

 private:
  // Steepest descent on the energy of a linear normal spring of k_n (frictionless, no damping,
  // whatever the run's law: the same start for every law) with a capped displacement, until the
  // largest overlap is below system.relax_overlap (in d_m) or after system.relax_steps iterations.
  // Returns the iterations done.
  std::int64_t relax() {
    const HookeLaw soft{p_.contact.k_n, 0.0, 0.0, 0.0, 0.0};
    const double alpha = 0.1 / p_.contact.k_n, cap = 0.05 * p_.system.d_small;
    std::int64_t it = 0;
    rebuild();
    for (; it < p_.system.relax_steps; ++it) {
      compute_forces(sys_, list_, plan_, box_, soft, ForceOptions::forces_only(), kernel_);
      if (it % 100 == 0 && max_overlap(sys_, list_, box_) < p_.system.relax_overlap) break;
      const double max_dr2 = descend(sys_, box_, alpha, cap);
      if (!(max_dr2 < 1e299)) fail("relaxation produced a non-finite position");
      if (2.0 * std::sqrt(max_dr2) > run_.skin) rebuild();
    }
    rebuild();
    return it;
  }

  // The newton kernel's flat slots hold the near ones only (kernels/host/pair_plan.hpp): selected
  // again, after this step's drift and before its forces, once the travel bound reaches their
  // margin. Returns whether it selected (charged to the list's stage).
  bool keep_near_slots(const DriftMaxima& moved) {
    if (!plan_.travelled(moved.step2, run_.dgamma, run_.cutoff)) return false;
    Lap<ExecSpace> lap(profile_);
    law_.visit([&](const auto& law) { plan_.select_near(sys_, box_, list_, law, run_.skin); });
    lap(&StageTimes::neighbors);
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw SimulationError("sheardem: " + what + " at step " + std::to_string(step_) + " (strain " +
                          std::to_string(strain_) + "); the run stops. Try a smaller run.dt (now " +
                          std::to_string(p_.run.dt) + ", stability bound " + std::to_string(p_.run.dt_max) + ")");
  }

  // What the list builds for the kernel's shape: gather the share slots, newton the host pair
  // plan (and the share slots too where the box has too few cell rows for stripes: it gathers).
  // A test comparing the shapes sets both before the build.
  void shape_list() {
    const bool newton = kernel_ == ForceKernel::newton;
    list_.shares = !newton || !HostPairPlan<ExecSpace>::stripes_in(cells_.nc);
    plan_.wanted = newton;
  }

  Params p_;
  RunSettings run_;
  System<ExecSpace> sys_;
  Box box_;
  CellList<ExecSpace> cells_;
  NeighborList<ExecSpace> list_;
  HostPairPlan<ExecSpace> plan_;  // the newton kernel's walk of the list (host backends)
  ContactHistory<ExecSpace> history_;
  ContactModel law_;
  IntegratorOptions iopt_;
  EnergyBudget energy_;
  Rng rng_{1};  // the run's generator (initial state today); checkpointed
  double dgamma_since_rebuild_ = 0.0;
  double strain_ = 0.0;
  double overlap0_ = 0.0;  // largest overlap at the start of shear
  std::int64_t step_ = 0, rebuilds_ = 0, relax_steps_done_ = 0;
  bool force_rebuild_ = false, list_valid_ = false, history_loaded_ = false;
  StageTimes* profile_ = nullptr;
  ForceKernel kernel_ = default_force_kernel<ExecSpace>();
};

}  // namespace sheardem
