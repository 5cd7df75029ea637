// `sheardem sweep`: runs the (point, seed) runs of a Plan as child processes of the sheardem
// executable (`<exe> run <dir>/sweep_point.toml --out <dir> --quiet [--restart]`), at most
// `jobs` at once, each with OMP_NUM_THREADS = max(1, cores / jobs) and its stdout and stderr in
// <dir>/run.log; skips complete runs, resumes interrupted ones from their checkpoint, writes the
// seed ensembles and the index <out>/sweep.h5 (docs/output-format.md "Sweeps"). The same sweep
// over MPI ranks, as Slurm array tasks, and their collection: docs/scale-out.md.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "sweep/sweep.hpp"

namespace sheardem::sweep {

struct Options {
  std::string deck_path;
  std::vector<std::string> overrides;  // --set, applied to every point before its swept values
  std::string out;                     // overrides output.dir when not empty
  int jobs = 0;                        // 0: [sweep] jobs
  bool dry_run = false;                // validate and list the runs, start nothing, write nothing
  bool quiet = false;                  // only failures and the closing line
  std::string executable = "/proc/self/exe";
  int threads = 0;                     // threads per run; 0: max(1, cores / jobs) (MPI: cores / ranks on the node)
  // Scale-out (docs/scale-out.md)
  long run_index = -1;                 // --run I: run only run I (0-based, plan order) in this process
  bool collect = false;                // --collect: ensembles and sweep.h5 from the folders, run nothing
  std::string emit_slurm;              // --emit-slurm FILE: write a Slurm job-array script, run nothing
  std::vector<std::string> slurm_options;  // --slurm-option: extra #SBATCH lines
  double heartbeat_s = 5.0;            // MPI: a worker's heartbeat; silent for 6 of them = lost
  // How a run is run in this process (MPI workers, --run I): set by the command line, which owns
  // the simulation stage (the sweep library does not depend on it). Returns the exit status.
  std::function<int(const Run&, bool restart)> in_process;
};

// What a run's folder holds now.
enum class State { complete, resume, fresh };
// complete: <dir>/run.complete exists; resume: <dir>/checkpoint.h5 exists; fresh otherwise.
// Throws DeckError when <dir>/deck.resolved.toml is of another deck than the run's (a stale
// folder: the sweep never overwrites a run it did not make).
State run_state(const Run& r);
const char* state_name(State s);

std::string run_label(const Plan& plan, const Run& r);  // "<point>/seed<k>"
// The point's ensemble spectrum (<out>/<point>/<spectrum.file>); "" when [spectrum] is disabled.
std::string ensemble_path(const Plan& plan, std::size_t point);
// Writes the ensemble of a point when all its seeds are complete and have spectrum files;
// returns false (and writes nothing) otherwise. Throws std::runtime_error from the writer.
bool write_point_ensemble(const Plan& plan, std::size_t point);
// Rewrites <out>/sweep.h5 from what the folders hold now.
void write_index(const Plan& plan);

// The whole command: exit status 0 when every run is complete, 1 when some run failed (after
// all others have finished). Throws DeckError (exit 2) before starting anything. Dispatches to
// the MPI scheduler under an MPI launcher, to run_one / collect / emit_slurm for their options.
int run_sweep(const Options& o);
int run_one(const Options& o);      // --run I
int collect(const Options& o);      // --collect: 0 when every run is complete, 1 otherwise
int emit_slurm(const Options& o);   // --emit-slurm FILE

}  // namespace sheardem::sweep
