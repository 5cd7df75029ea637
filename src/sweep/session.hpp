// The bookkeeping every way of running a sweep shares -- child processes on one machine
// (runner.cpp), MPI ranks (mpi/), Slurm array tasks (`--run I`, `--collect`): the
// plan and the state of its runs, the folder lock, what a finished run leaves behind (run.where),
// the point ensembles, the index sweep.h5 and the closing line. Host code, no Kokkos.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "sweep/runner.hpp"

namespace sheardem::sweep {

// Where and how a run was run: <dir>/run.where, one `name value` line each, written when the run
// finishes; read into sweep.h5 /runs/*.
struct Where {
  std::string how;      // "local" (child process), "mpi" (in a worker rank), "task" (--run I); "" unknown
  int rank = -1;        // the MPI rank that ran it; -1 when not under MPI
  std::string host;     // host name
  double wall_s = -1.0; // wall time of the run's last start, seconds; < 0 unknown
};
void write_where(const Run& r, const Where& w);
Where read_where(const Run& r);  // how = "" when the file is absent or unreadable
std::string host_name();
int available_cores();           // cores this process may run on (its affinity mask)

// Runs `r` in this process through o.in_process, its stdout and stderr appended to <dir>/run.log
// (with the `# sheardem sweep` header line a child's log gets). Returns the run's exit status
// (o.in_process maps failures to statuses as `sheardem run` does).
int run_in_process(const Options& o, const Run& r, bool restart, int threads, const std::string& how);

class Session {
 public:
  // make_plan and the state of every run; throws DeckError (a stale folder among them).
  explicit Session(const Options& o);

  const Plan& plan() const { return plan_; }
  const Options& options() const { return o_; }
  State state(std::size_t run) const { return state_[run]; }
  State refresh(std::size_t run);              // re-reads a run's folder (a re-queued run)
  std::vector<std::size_t> todo() const;       // runs not complete, in plan order
  int n_complete() const { return n_complete_; }

  // "sweep: P points x S seeds = R runs (c complete, r to resume, n new); <how>; output in <out>/"
  void announce(const std::string& how) const;
  void dry_run_listing() const;
  // The folder lock: one sweep at a time per folder. Throws std::runtime_error when held.
  void lock();

  // "sweep: start <label> (<state>) <where> [k/n]"
  void started(std::size_t run, const std::string& where);
  // A finished run: the done / FAILED line, run.where when it succeeded, the point's ensemble
  // when its seeds are complete, the index rewritten. `failure` says what went wrong ("" when ok).
  void finished(std::size_t run, bool ok, double wall, const Where& w, const std::string& failure);
  // A run that will not be run (lost too often, no worker left): counted as failed.
  void abandoned(std::size_t run, const std::string& why);
  // Ensembles of every complete point not yet written, the index, the closing line; the exit
  // status: 0 every run complete, 1 some run or ensemble failed.
  int finish();

  void say(const std::string& line) const;

 private:
  void try_ensemble(std::size_t point);

  Options o_;
  Plan plan_;
  std::vector<State> state_;
  std::vector<bool> ensemble_tried_;
  int n_complete_ = 0, n_todo_ = 0, started_ = 0, done_ = 0, succeeded_ = 0, failed_ = 0;
  int ensembles_ = 0, ensemble_failures_ = 0;
  int lock_fd_ = -1;
  double t0_ = 0.0;

 public:
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session();
};

// Before Kokkos starts: the threads of a `--run I` process, or mpi_prepare.
std::shared_ptr<void> before_kokkos(const Options& o);

// The MPI sweep (mpi/launch.cpp): true when this process was started by an MPI launcher
// with more than one rank (mpirun, mpiexec, srun) and this build has MPI.
bool mpi_launched();
// Before Kokkos starts: MPI_Init, and this rank's device and threads (KOKKOS_DEVICE_ID,
// KOKKOS_NUM_THREADS). Returns a handle whose destruction finalises MPI (after Kokkos).
std::shared_ptr<void> mpi_prepare(const Options& o);
int run_sweep_mpi(const Options& o);

}  // namespace sheardem::sweep
