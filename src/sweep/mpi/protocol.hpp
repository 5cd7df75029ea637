// `mpirun -np R sheardem sweep DECK` (docs/scale-out.md): rank 0 schedules the sweep's runs over
// ranks 1..R-1, the next run to the next free rank; each worker runs its run in its own process
// (through Options::in_process) on its own device with its share of the node's cores. Rank 0 owns
// every shared file (sweep.h5, the ensembles, run.where); a worker writes only its run's folder.
//   launch.cpp     MPI_Init, this rank's threads and device (mpi_prepare), who does what (run_sweep_mpi)
//   scheduler.cpp  rank 0: the queue, dispatch, lost ranks (schedule)
//   worker.cpp     ranks 1..R-1: runs what rank 0 assigns, a heartbeat beside it (work)
//
// Messages (all small, MPI_BYTE): worker -> 0: ready (host, threads, device), heartbeat, done
// (run, status, wall); 0 -> worker: assign (run, restart), stop. A worker's heartbeat comes from a
// thread of its own that makes every MPI call of the worker after MPI_Init (MPI_THREAD_SERIALIZED),
// while the run computes on the main thread (where Kokkos was initialised). Rank 0 never blocks on
// a worker: it polls (MPI_Iprobe) and calls a worker lost after 6 heartbeats of silence; its run
// goes back to the queue (at most 3 tries), and when no worker is left the sweep stops naming the
// runs not done. Under Open MPI that needs `mpirun --enable-recovery` (else mpirun itself stops
// every rank when one dies; rank 0 then names the runs in flight, and a second mpirun resumes).
// This header: what the three files share (internal to sweep/mpi/).
#pragma once
#include <chrono>
#include <cstdint>

#include "sweep/session.hpp"

namespace sheardem::sweep::mpi {

using Clock = std::chrono::steady_clock;
inline double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

enum Tag : int { kReady = 11, kHeartbeat = 12, kDone = 13, kAssign = 14, kStop = 15 };

struct ReadyMsg {
  char host[64];
  std::int32_t threads;
  std::int32_t device;  // -1: no device backend
};
struct AssignMsg {
  std::int64_t run;
  std::int64_t restart;
};
struct DoneMsg {
  std::int64_t run;
  std::int64_t status;
  double wall;
};

// What mpi_prepare found; read by run_sweep_mpi.
struct Layout {
  bool active = false;  // MPI initialised here with > 1 rank
  bool lost = false;    // rank 0 gave up on a rank: MPI_Finalize would wait for it
  int status = 0;       // rank 0's exit status, for MPI_Abort
  int rank = 0, size = 1;
  int threads = 1, device = -1;
};

// Rank 0: every run of the session over ranks 1..layout.size-1; sets layout.lost when it gives up
// on a rank. Returns the sweep's exit status (Session::finish).
int schedule(Session& session, Layout& layout);

// A worker rank: runs what rank 0 assigns until it says stop.
int work(const Options& o, const Plan& plan, const Layout& layout);

// The stop message to rank k (a worker waiting for a run, or one that is done).
void send_stop(int k);

}  // namespace sheardem::sweep::mpi
