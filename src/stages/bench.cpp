#include "stages/bench.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "deck/deck.hpp"
#include "io/atomic_write.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot.hpp"
#include "spectrum/spectrum.hpp"
#include "stages/lammps_input.hpp"
#include "stages/live_views.hpp"
#include "stages/restart.hpp"
#include "stages/run.hpp"
#include "stages/simulation.hpp"

namespace sheardem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class ExecSpace>
BenchRow bench_one(const Params& p, const std::string& deck, const BenchOptions& opt, const std::string& backend) {
  BenchRow r;
  r.n = p.system.n_particles;
  r.backend = backend;
  r.threads = ExecSpace().concurrency();
  const LiveViews live(ExecSpace::memory_space::name());  // (before the Simulation allocates)
  Simulation<ExecSpace> sim(p);
  ForceKernel kernel;
  if (force_kernel_named(opt.force_kernel, kernel)) sim.use_force_kernel(kernel);
  sim.initialize();
  const std::int64_t every = p.output.timeseries_every > 0 ? p.output.timeseries_every : 1000;
  auto advance = [&](std::int64_t steps) {  // the production loop's work, output excluded
    for (std::int64_t s = 0; s < steps; ++s) {
      const bool row = (sim.step_count() + 1) % every == 0;
      sim.step(row);
      if (row) sim.record();
    }
  };
  advance(opt.warm);
  const std::int64_t rebuilds0 = sim.rebuilds(), selections0 = sim.near_selections();
  ExecSpace().fence();
  auto t0 = Clock::now();
  advance(opt.steps);
  ExecSpace().fence();
  r.seconds = since(t0);
  r.steps = opt.steps;
  r.rebuilds = sim.rebuilds() - rebuilds0;
  r.near_selections = sim.near_selections() - selections0;
  r.particle_steps_per_s = double(r.n) * double(r.steps) / r.seconds;
  sim.set_profile(&r.stages);
  advance(opt.steps);
  sim.set_profile(nullptr);
  // list and contacts of the current state
  {
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.neighbors().count);
    double slots = 0;
    for (std::size_t i = 0; i < cnt.extent(0); ++i) slots += cnt(i);
    r.neighbors_per_particle = slots / double(r.n);
    sim.step(true);
    const auto& plan = sim.host_plan();
    if (plan.active()) r.near_per_particle = double(plan.flat_held) / double(r.n);
    const Totals t = sim.record();
    r.contacts_per_particle = 2.0 * t.contacts / double(r.n);
  }
  r.bytes_per_particle = live.bytes() / double(r.n);
  if (opt.spectrum) {
    spectrum::SpectrumAccumulator<ExecSpace> acc(int(r.n), p.system.box_length, 1.0, spectrum::options_from(p.spectrum));
    acc.sample(sim.system(), sim.box(), sim.strain());  // plans, first touch
    const int k = 5;
    t0 = Clock::now();
    for (int s = 0; s < k; ++s) acc.sample(sim.system(), sim.box(), sim.strain());
    ExecSpace().fence();
    r.spectrum_ms = 1e3 * since(t0) / k;
  }
  if (opt.output) {
    const auto dir = std::filesystem::temp_directory_path() / fmt::format("sheardem-bench-{}", ::getpid());
    std::filesystem::create_directories(dir);
    t0 = Clock::now();
    io::write_snapshot((dir / "snapshot.h5").string(), make_snapshot(sim, deck));
    r.snapshot_ms = 1e3 * since(t0);
    t0 = Clock::now();
    io::write_checkpoint((dir / "checkpoint.h5").string(), make_checkpoint(sim, deck));
    r.checkpoint_ms = 1e3 * since(t0);
    std::filesystem::remove_all(dir);
  }
  return r;
}

BenchRow bench_dispatch(const Params& p, const std::string& deck, const BenchOptions& opt) {
  const std::string& b = p.run.backend;
#ifdef KOKKOS_ENABLE_SERIAL
  if (b == "serial") return bench_one<Kokkos::Serial>(p, deck, opt, "Serial");
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  if (b == "openmp") return bench_one<Kokkos::OpenMP>(p, deck, opt, "OpenMP");
#endif
#ifdef KOKKOS_ENABLE_CUDA
  if (b == "cuda") return bench_one<Kokkos::Cuda>(p, deck, opt, "Cuda");
#endif
  if (b == "default") return bench_one<Kokkos::DefaultExecutionSpace>(p, deck, opt, Kokkos::DefaultExecutionSpace::name());
  throw std::runtime_error("run.backend = \"" + b + "\" is not enabled in this Kokkos build (" + p.source + ")");
}

std::string json_row(const BenchRow& r) {
  const double ps = double(r.n) * double(r.steps) * 1e-9;  // ns per particle-step
  const StageTimes& s = r.stages;
  return fmt::format(
      "{{\"n\": {}, \"backend\": \"{}\", \"threads\": {}, \"steps\": {}, \"seconds\": {:.6g}, "
      "\"particle_steps_per_s\": {:.6g}, \"rebuilds\": {}, \"ns_per_particle_step\": {{\"integrate\": {:.4g}, "
      "\"binning\": {:.4g}, \"neighbors\": {:.4g}, \"history\": {:.4g}, \"forces\": {:.4g}, \"total_fenced\": {:.4g}}}, "
      "\"neighbors_per_particle\": {:.4g}, \"near_owner_slots_per_particle\": {:.4g}, \"near_selections\": {}, "
      "\"contacts_per_particle\": {:.4g}, \"bytes_per_particle\": {:.5g}, "
      "\"spectrum_ms_per_sample\": {:.5g}, \"snapshot_ms\": {:.5g}, \"checkpoint_ms\": {:.5g}}}",
      r.n, r.backend, r.threads, r.steps, r.seconds, r.particle_steps_per_s, r.rebuilds, s.integrate / ps,
      s.binning / ps, s.neighbors / ps, s.history / ps, s.forces / ps, s.total() / ps, r.neighbors_per_particle,
      r.near_per_particle, r.near_selections, r.contacts_per_particle, r.bytes_per_particle, r.spectrum_ms, r.snapshot_ms, r.checkpoint_ms);
}

}  // namespace

int run_bench(const std::string& deck_path, const std::vector<std::string>& overrides, const BenchOptions& opt) {
  std::vector<BenchRow> rows;
  std::string banner;
  for (const std::int64_t n : opt.sizes) {
    std::vector<std::string> o = overrides;
    o.push_back(fmt::format("system.n_particles={}", n));
    const Params p = load_deck(deck_path, o);
    const std::string deck = resolved_toml(p);
    if (banner.empty()) {
      banner = build_banner(p.run.backend == "default" ? Kokkos::DefaultExecutionSpace::name() :
                            p.run.backend == "openmp" ? "OpenMP" : p.run.backend == "serial" ? "Serial" : p.run.backend);
      fmt::print("{}", banner);
      fmt::print("scene: {} phi = {} rate = {} dt = {} skin = {} | warm {} steps, timed {} steps (+{} with stage timers)\n",
                 deck_path, p.system.phi, p.shear.rate, p.run.dt, p.run.skin, opt.warm, opt.steps, opt.steps);
      fmt::print("{:>8} {:>7} {:>12} {:>9} {:>5} | ns/particle-step: {:>6} {:>6} {:>6} {:>6} {:>6} | {:>5} {:>6} {:>5} {:>6} | {:>9} {:>8} {:>8}\n",
                 "N", "threads", "p-steps/s", "rebuilds", "sel", "integ", "bin", "list", "hist", "force", "nbr/p", "near/p", "Z",
                 "B/p", "spec ms", "snap ms", "ckpt ms");
    }
    if (!opt.lammps_dir.empty()) {
      std::filesystem::create_directories(opt.lammps_dir);
      LammpsRun lr;
      lr.warm_steps = opt.warm;
      lr.measured_steps = opt.steps;
      io::write_text_atomically(fmt::format("{}/in.N{}.lmp", opt.lammps_dir, n), lammps_input(p, lr));
    }
    const BenchRow r = bench_dispatch(p, deck, opt);
    const double ps = double(r.n) * double(r.steps) * 1e-9;
    fmt::print("{:>8} {:>7} {:>12.4g} {:>9} {:>5} | ns/particle-step: {:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f} | {:>5.2f} {:>6.2f} {:>5.2f} {:>6.0f} | {:>9.2f} {:>8.1f} {:>8.1f}\n",
               r.n, r.threads, r.particle_steps_per_s, r.rebuilds, r.near_selections, r.stages.integrate / ps, r.stages.binning / ps,
               r.stages.neighbors / ps, r.stages.history / ps, r.stages.forces / ps, r.neighbors_per_particle,
               r.near_per_particle, r.contacts_per_particle, r.bytes_per_particle, r.spectrum_ms, r.snapshot_ms, r.checkpoint_ms);
    std::fflush(stdout);
    rows.push_back(r);
  }
  // cost per step against N: least-squares slope of log(seconds per step) on log N
  double slope = std::nan("");
  if (rows.size() >= 2) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& r : rows) {
      const double a = std::log(double(r.n)), b = std::log(r.seconds / double(r.steps));
      sx += a; sy += b; sxx += a * a; sxy += a * b;
    }
    const double m = double(rows.size());
    slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    fmt::print("cost per step ~ N^{:.3f} (least squares over {} sizes; 1 = linear)\n", slope, rows.size());
  }
  if (!opt.json.empty()) {
    std::string j = "{\"sheardem\": [\n";
    for (std::size_t k = 0; k < rows.size(); ++k) j += "  " + json_row(rows[k]) + (k + 1 < rows.size() ? ",\n" : "\n");
    j += fmt::format("], \"slope\": {}}}\n", std::isfinite(slope) ? fmt::format("{:.4f}", slope) : "null");
    io::write_text_atomically(opt.json, j);
  }
  return 0;
}

}  // namespace sheardem
