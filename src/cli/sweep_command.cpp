// `sheardem sweep DECK [--jobs J] [--threads T] [--out DIR] [--dry-run] [--quiet] [--set k=v ...]`:
// the grid of a deck's [sweep] section, every (point, seed) run as a child `sheardem run`, seed
// ensembles of the spectra and the index sweep.h5 (src/sweep/, docs/deck.md "[sweep]"). Under
// mpirun / srun the runs go to the worker ranks, in-process; `--run I`, `--collect` and
// `--emit-slurm FILE` are the Slurm job-array workflow (docs/scale-out.md).
// Exit status: 0 every run complete, 2 bad input (nothing started), 1 some run failed.
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/guarded.hpp"
#include "deck/deck.hpp"
#include "stages/run.hpp"
#include "sweep/session.hpp"

namespace sheardem::cli {

namespace {

// One run in this process, exactly as the child `sheardem run <dir>/sweep_point.toml --out <dir>
// --quiet [--restart]` of a local sweep runs it (the same deck file, so the same outputs).
// Failures map to the exit statuses of `sheardem run` (cli/guarded.hpp).
int run_here(const sweep::Run& r, bool restart) {
  return guarded([&] {
    const Params p = load_deck(r.dir + "/sweep_point.toml", {});
    RunOptions opt;
    opt.out_dir = r.dir;
    opt.restart = restart;
    opt.quiet = true;
    return run_simulation(p, resolved_toml(p), opt);
  });
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto opt = std::make_shared<sweep::Options>();
  opt->in_process = run_here;
  Command c;
  c.app = parent.add_subcommand("sweep", "run the grid of points x seeds of a deck's [sweep] section");
  c.app->add_option("deck", opt->deck_path, "input deck (TOML) with a [sweep] section")->required();
  c.app->add_option("--jobs,-j", opt->jobs, "runs at the same time (default: [sweep] jobs, else 1)")
      ->check(CLI::Range(1, 1024));
  c.app->add_option("--threads-per-run", opt->threads,
                    "OpenMP threads per run (default: cores / jobs; under MPI: cores / worker ranks on the node)")
      ->check(CLI::Range(1, 4096));
  c.app->add_option("--out", opt->out, "sweep output directory (default: output.dir of the deck)");
  c.app->add_flag("--dry-run", opt->dry_run, "validate every point, list the runs and what would be done");
  c.app->add_flag("--quiet", opt->quiet, "print only failures and the closing line");
  c.app->add_option("--set", opt->overrides, "override a deck value of every point: section.key=value (repeatable)");
  auto* run = c.app->add_option("--run", opt->run_index,
                                "run only run I (0-based, the order of --dry-run) in this process: a Slurm array task")
                  ->check(CLI::NonNegativeNumber);
  auto* collect = c.app->add_flag("--collect", opt->collect,
                                  "write the ensembles of complete points and sweep.h5 from the folders; run nothing");
  auto* emit = c.app->add_option("--emit-slurm", opt->emit_slurm,
                                 "write a Slurm job-array script (one task per run) to FILE; run nothing");
  c.app->add_option("--slurm-option", opt->slurm_options,
                    "an extra #SBATCH line for --emit-slurm, e.g. '--time=12:00:00' (repeatable)");
  c.app->add_option("--heartbeat", opt->heartbeat_s,
                    "MPI: seconds between a worker's heartbeats; 6 silent ones and its run is re-queued (default 5)")
      ->check(CLI::Range(0.05, 3600.0));
  run->excludes(collect)->excludes(emit);
  collect->excludes(emit);
  c.before_kokkos = [opt] { return sweep::before_kokkos(*opt); };
  c.run = [opt] { return sweep::run_sweep(*opt); };  // DeckError -> exit 2 in main
  return c;
}

}  // namespace sheardem::cli
