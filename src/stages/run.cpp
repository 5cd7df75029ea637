#include "stages/run.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "deck/deck.hpp"
#include "deck/resolved_attr.hpp"
#include "io/atomic_write.hpp"
#include "io/checkpoint.hpp"
#include "io/file_check.hpp"
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"
#include "sheardem/config.hpp"
#include "spectrum/spectrum.hpp"
#include "stages/restart.hpp"
#include "stages/simulation.hpp"
#include "core/steady_state.hpp"
#include "stages/timeseries_row.hpp"
#include "stages/watchdog.hpp"

namespace sheardem {
namespace {

using Clock = std::chrono::steady_clock;

std::string human_seconds(double s) {
  if (!(s < 1e9)) return "?";
  const long v = long(s);
  if (v >= 3600) return fmt::format("{}h{:02d}m", v / 3600, int(v % 3600 / 60));
  if (v >= 60) return fmt::format("{}m{:02d}s", v / 60, int(v % 60));
  return fmt::format("{:.1f}s", s);
}

template <class ExecSpace>
class Runner {
 public:
  Runner(const Params& p, const std::string& deck, const RunOptions& o)
      : p_(p), deck_(deck), opt_(o), sim_(p),
        spectrum_(p.spectrum, int(p.system.n_particles), p.system.box_length, 1.0),
        series_(timeseries_columns()) {
    dir_ = o.out_dir.empty() ? p.output.dir : o.out_dir;
    ForceKernel k;
    if (force_kernel_named(o.force_kernel, k)) {
      sim_.use_force_kernel(k);
      fmt::print("force kernel: {} (--force-kernel)\n", o.force_kernel);
    }
  }

  int run() {
    try {
      std::filesystem::create_directories(dir_);
      io::write_text_atomically(dir_ + "/.sheardem_write_test", "");  // writable, not only present
      std::filesystem::remove(dir_ + "/.sheardem_write_test");
    } catch (const std::exception& e) {
      const bool flag = !opt_.out_dir.empty();
      throw DeckError(fmt::format("{}: {} = \"{}\": cannot write there ({}); allowed: a directory this user can create "
                                  "and write",
                                  p_.source, flag ? "--out" : "output.dir", dir_, e.what()),
                      "output.dir");
    }
    const auto t0 = Clock::now();
    std::string from;  // the checkpoint a restart reads (checkpoint.h5, or .prev after a fallback)
    if (opt_.restart) {  // before deck.resolved.toml: a refused restart leaves the folder as it was
      const io::Checkpoint c = io::read_checkpoint(
          dir_ + "/checkpoint.h5", &from,
          [&](const io::Checkpoint& k, const std::string& file) { check_restart(p_, deck_, k, file); });
      restore_checkpoint(sim_, c);
      restore_spectrum(c, from);
      snapshots_ = snapshots_up_to(c.step);
    }
    io::write_text_atomically(dir_ + "/deck.resolved.toml", deck_);
    if (opt_.restart) {
      const std::string ts = dir_ + "/timeseries.h5";
      if (std::filesystem::exists(ts)) {
        const io::TimeSeries old = io::read_timeseries(ts);
        keep_rows_up_to(old, double(sim_.step_count()));
      }
      fmt::print("restart: step {} strain {:.6g} from {}{}\n", sim_.step_count(), sim_.strain(), from,
                 spectrum_.enabled() ? fmt::format(", in-situ spectrum at {} samples", spectrum_.samples()) : "");
    } else {
      sim_.initialize();
      fmt::print("initial state: N = {}, L = {:.6g}, phi = {}, relaxed in {} steepest-descent steps\n",
                 p_.system.n_particles, p_.system.box_length, p_.system.phi, sim_.relax_steps_done());
      record_row();
    }
    series_.string_attrs[deck::kResolvedDeckAttr] = deck_;
    series_.string_attrs["units"] = "m = 1, d_m = 1, t_m = eta_n / k_n; stresses per unit area";
    series_.double_attrs["k_n"] = p_.contact.k_n;
    std::vector<double> snap_strains = p_.output.snapshot_strains;
    std::sort(snap_strains.begin(), snap_strains.end());
    std::size_t next_snap = 0;
    while (next_snap < snap_strains.size() && snap_strains[next_snap] < sim_.strain() + 1e-12 && sim_.step_count() > 0)
      ++next_snap;
    if (sim_.step_count() == 0 && p_.output.snapshot_every > 0) write_snapshot();

    const std::int64_t total = p_.run.steps, ts_every = p_.output.timeseries_every;
    const std::int64_t first = sim_.step_count();
    auto last_progress = Clock::now();
    const auto loop_start = Clock::now();
    while (sim_.step_count() < total) {
      const std::int64_t s = sim_.step_count() + 1;
      sim_.step(s % ts_every == 0 || s == total);
      spectrum_.after_step(s, sim_.strain(), sim_.system(), sim_.box());  // in-situ E(k), if enabled
      if (s % ts_every == 0 || s == total) record_row();
      bool snap = p_.output.snapshot_every > 0 && s % p_.output.snapshot_every == 0;
      while (next_snap < snap_strains.size() && sim_.strain() >= snap_strains[next_snap] - 1e-12) {
        snap = true;
        ++next_snap;
      }
      if (snap) write_snapshot();
      if (s % p_.output.checkpoint_every == 0 || s == total)
        if (!write_checkpoint(s == opt_.abandon_mid_checkpoint_at_step)) return 137;  // as if killed (tests)
      if (!opt_.quiet && p_.run.progress_seconds > 0 &&
          std::chrono::duration<double>(Clock::now() - last_progress).count() >= p_.run.progress_seconds) {
        last_progress = Clock::now();
        progress(first, loop_start);
      }
      if (s == opt_.abandon_after_step) return 137;  // as if killed here (tests)
    }
    const double wall = std::chrono::duration<double>(Clock::now() - loop_start).count();
    if (const auto f = spectrum_.finish(dir_, deck_); !f.empty())
      fmt::print("spectrum: {} samples -> {}\n", spectrum_.samples(), f);
    summary(wall, double(sim_.step_count() - first),
            std::chrono::duration<double>(Clock::now() - t0).count());
    // The very last action: a run directory with run.complete holds the final outputs (sweeps skip it).
    io::write_text_atomically(dir_ + "/run.complete", fmt::format("sheardem {}\nsteps {}\nstrain {}\n",
                                                                  SHEARDEM_VERSION, sim_.step_count(), sim_.strain()));
    return 0;
  }

 private:
  // The rows of the time series up to the checkpoint's step: it is written before each checkpoint
  // (write_checkpoint), so it always reaches the step of the checkpoint a restart reads.
  void keep_rows_up_to(const io::TimeSeries& old, double step) {
    const auto& steps = old.column("step");
    if (old.rows() == 0 || steps.back() < step)
      std::fprintf(stderr, "sheardem: warning: %s/timeseries.h5 ends at step %.0f, before the checkpoint's step %.0f: "
                   "the rows in between are missing (a folder written before sheardem wrote the time series first)\n",
                   dir_.c_str(), old.rows() ? steps.back() : -1.0, step);
    for (const auto& name : series_.names)
      if (std::find(old.names.begin(), old.names.end(), name) == old.names.end())
        throw io::FileError(fmt::format("{}/timeseries.h5: /@columns: no '{}' column (this sheardem writes it): "
                                        "the restart cannot continue this time series", dir_, name));
    for (std::size_t r = 0; r < old.rows(); ++r) {
      if (steps[r] > step) break;
      std::vector<double> row;
      for (const auto& name : series_.names) row.push_back(old.column(name)[r]);
      series_.add_row(row);
    }
  }

  // The in-situ spectrum from the checkpoint: its samples so far, or (version 1 checkpoints,
  // which cannot hold them) afresh from here, said on stderr.
  void restore_spectrum(const io::Checkpoint& c, const std::string& from) {
    if (c.format_version < 2) {
      if (spectrum_.enabled())
        std::fprintf(stderr,
                     "sheardem: warning: %s is a version %lld checkpoint, which holds no in-situ spectrum: the "
                     "spectrum restarts at step %lld (strain %.6g); %s/%s will hold only the samples from here on\n",
                     from.c_str(), (long long)c.format_version, (long long)c.step, c.strain, dir_.c_str(),
                     p_.spectrum.file.c_str());
      return;
    }
    spectrum_.restore(c.spectrum, from);
  }

  void record_row() {
    const Totals t = sim_.record();
    const RowContext c = row_context(sim_);
    series_.add_row(timeseries_row(t, c));
    check_health(sim_, t, c);  // the stability watchdog (stages/watchdog.hpp): exit 3 past a bound
  }

  void write_snapshot() {
    const auto snap = make_snapshot(sim_, deck_);
    const std::string name = fmt::format("snapshot_{:09d}.h5", sim_.step_count());
    io::write_snapshot(dir_ + "/" + name, snap);
    snapshots_.emplace_back(sim_.time(), name);
    io::write_snapshot_collection(dir_ + "/snapshots.xmf", snapshots_);
  }

  // The time series and the spectrum so far first, the checkpoint last: a kill between them
  // leaves outputs that reach past the checkpoint, which a restart truncates (keep_rows_up_to),
  // never a hole. Each write is atomic. Returns false when `abandon` (tests) stops it between.
  bool write_checkpoint(bool abandon = false) {
    sim_.record();  // flush the per-particle tallies into the budget (a restart starts from zero)
    io::Checkpoint c = make_checkpoint(sim_, deck_);
    c.spectrum = spectrum_.state();  // this step's sample included (the loop samples before)
    io::write_timeseries(dir_ + "/timeseries.h5", series_);
    spectrum_.finish(dir_, deck_);  // the spectrum so far, so a kill loses one interval at most
    if (abandon) return false;
    io::write_checkpoint(dir_ + "/checkpoint.h5", c);
    sim_.request_rebuild();  // the restarted run rebuilds here too: identical trajectories
    return true;
  }

  // The snapshots a restart at `step` keeps listing in snapshots.xmf: the snapshot_<step>.h5 files
  // of this folder up to that step (later ones are written again by the restarted run).
  std::vector<std::pair<double, std::string>> snapshots_up_to(std::int64_t step) const {
    std::vector<std::pair<std::int64_t, std::string>> found;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      long long k = -1;
      char tail[8] = {0};
      if (std::sscanf(name.c_str(), "snapshot_%lld.%3s", &k, tail) == 2 && std::string(tail) == "h5" && k >= 0 &&
          k <= step && name == fmt::format("snapshot_{:09d}.h5", k))
        found.emplace_back(k, name);
    }
    std::sort(found.begin(), found.end());
    std::vector<std::pair<double, std::string>> out;
    for (const auto& [k, name] : found) out.emplace_back(double(k) * p_.run.dt, name);
    return out;
  }

  void progress(std::int64_t first, Clock::time_point start) {
    const double el = std::chrono::duration<double>(Clock::now() - start).count();
    const double done = double(sim_.step_count() - first);
    const double sps = done / el, left = double(p_.run.steps - sim_.step_count()) / sps;
    std::fprintf(stderr, "[sheardem] strain %.4f / %.4f  step %lld  %.3g steps/s  %.3g particle-steps/s  ETA %s\n",
                 sim_.strain(), double(p_.run.steps) * p_.shear.rate * p_.run.dt, (long long)sim_.step_count(), sps,
                 sps * double(p_.system.n_particles), human_seconds(left).c_str());
  }

  void summary(double wall, double steps, double total_wall) {
    const double n = double(p_.system.n_particles);
    fmt::print("run finished: {} steps in {:.2f} s ({:.3g} steps/s, {:.3g} particle-steps/s; {:.2f} s with set-up)\n",
               (long long)steps, wall, steps / wall, steps * n / wall, total_wall);
    const double kn = p_.contact.k_n;
    const auto win = steady_window(series_.column("strain"));
    fmt::print("steady state: {} rows with {:.3g} <= strain <= {:.3g} (means +- standard errors of 10 blocks)\n",
               win.count, win.lo, win.hi);
    struct Item { const char* col; const char* label; double scale; };
    const Item items[] = {{"shear_stress", "shear stress / k_n", 1.0 / kn},
                          {"pressure", "pressure / k_n", 1.0 / kn},
                          {"friction", "sigma_xy / p", 1.0},
                          {"temperature", "granular temperature T", 1.0},
                          {"temperature_rot", "rotational temperature", 1.0},
                          {"mean_spin", "mean spin", 1.0},
                          {"coordination", "coordination number Z", 1.0},
                          {"sliding_fraction", "sliding fraction", 1.0}};
    for (const auto& it : items) {
      const auto ms = block_mean(series_.column(it.col), win);
      std::string label = it.label;
      if (std::string(it.col) == "mean_spin") label = fmt::format("mean spin (-rate/2 = {:.4g})", -0.5 * p_.shear.rate);
      fmt::print("  {:<34} {:>13.6g} +- {:.2g}\n", label, ms.mean * it.scale, ms.error * it.scale);
    }
    const auto& e = sim_.energy();
    const auto& res = series_.column("energy_residual");
    fmt::print("energy budget: shear work {:.6g}, dissipation {:.6g} (normal {:.6g}, tangential {:.6g} of which "
               "sliding {:.6g}), residual {:.3g} ({:.2g} of the work)\n",
               e.work, e.diss_normal + e.diss_tangential, e.diss_normal, e.diss_tangential, e.diss_sliding,
               res.back(), e.work != 0 ? res.back() / e.work : 0.0);
    fmt::print("output: {}/ (timeseries.h5, checkpoint.h5, deck.resolved.toml{}{})\n", dir_,
               snapshots_.empty() ? "" : ", snapshot_*.h5 + snapshots.xmf",
               spectrum_.samples() > 0 ? ", " + p_.spectrum.file : std::string());
  }

  Params p_;
  std::string deck_;
  RunOptions opt_;
  std::string dir_;
  Simulation<ExecSpace> sim_;
  spectrum::InSituSpectrum<ExecSpace> spectrum_;
  io::TimeSeries series_;
  std::vector<std::pair<double, std::string>> snapshots_;
};

template <class ExecSpace>
int run_on(const Params& p, const std::string& deck, const RunOptions& o) {
  fmt::print("{}", build_banner(ExecSpace::name()));
  Runner<ExecSpace> r(p, deck, o);
  return r.run();
}

}  // namespace

std::string build_banner(const std::string& backend) {
  int threads = 1;
#ifdef KOKKOS_ENABLE_OPENMP
  if (backend == "OpenMP") threads = Kokkos::OpenMP().concurrency();
#endif
  return fmt::format(
      "sheardem {} | Kokkos {}.{}.{} | execution space {} ({} threads) | precision double{} | build {} | {}\n",
      SHEARDEM_VERSION, KOKKOS_VERSION / 10000, KOKKOS_VERSION / 100 % 100, KOKKOS_VERSION % 100, backend, threads,
      SHEARDEM_EXACT_ARITHMETIC ? ", no FMA contraction" : ", FMA contraction", SHEARDEM_BUILD_TYPE, SHEARDEM_CXX_COMPILER);
}

int run_simulation(const Params& p, const std::string& deck, const RunOptions& o) {
  const std::string& b = p.run.backend;
  if (b == "default") return run_on<Kokkos::DefaultExecutionSpace>(p, deck, o);
#ifdef KOKKOS_ENABLE_SERIAL
  if (b == "serial") return run_on<Kokkos::Serial>(p, deck, o);
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  if (b == "openmp") return run_on<Kokkos::OpenMP>(p, deck, o);
#endif
#ifdef KOKKOS_ENABLE_CUDA
  if (b == "cuda") return run_on<Kokkos::Cuda>(p, deck, o);
#endif
  throw std::runtime_error("run.backend = \"" + b + "\" is not enabled in this Kokkos build (" + p.source + ")");
}

}  // namespace sheardem
