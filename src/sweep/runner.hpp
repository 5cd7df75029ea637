// `sheardem sweep`: runs the (point, seed) runs of a Plan as child processes of the sheardem
// executable (`<exe> run <dir>/sweep_point.toml --out <dir> --quiet [--restart]`), at most
// `jobs` at once, each with OMP_NUM_THREADS = max(1, cores / jobs) and its stdout and stderr in
// <dir>/run.log; skips complete runs, resumes interrupted ones from their checkpoint, writes the
// seed ensembles and the index <out>/sweep.h5 (docs/output-format.md "Sweeps").
#pragma once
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
// all others have finished). Throws DeckError (exit 2) before starting anything.
int run_sweep(const Options& o);

}  // namespace sheardem::sweep
