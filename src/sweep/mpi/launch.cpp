// The MPI sweep's start (protocol.hpp): whether an MPI launcher started this process, MPI_Init and
// this rank's threads and device before Kokkos starts (mpi_prepare), then rank 0 to schedule and the
// others to work (run_sweep_mpi).
#include <fmt/format.h>
#include <Kokkos_Macros.hpp>
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#if defined(KOKKOS_ENABLE_CUDA)
#include <cuda_runtime_api.h>
#elif defined(KOKKOS_ENABLE_HIP)
#include <hip/hip_runtime_api.h>
#endif

#include "deck/deck.hpp"
#include "sweep/mpi/protocol.hpp"

namespace sheardem::sweep {

namespace {

mpi::Layout g_layout;

bool launcher_present() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  const char* procid = std::getenv("SLURM_PROCID");
  const char* ntasks = std::getenv("SLURM_STEP_NUM_TASKS");
  return procid != nullptr && ntasks != nullptr && std::atoi(ntasks) > 1;
}

int device_count() {
#if defined(KOKKOS_ENABLE_CUDA)
  int n = 0;
  return cudaGetDeviceCount(&n) == cudaSuccess ? n : 0;
#elif defined(KOKKOS_ENABLE_HIP)
  int n = 0;
  return hipGetDeviceCount(&n) == hipSuccess ? n : 0;
#else
  return 0;
#endif
}

}  // namespace

bool mpi_launched() { return g_layout.active; }

std::shared_ptr<void> mpi_prepare(const Options& o) {
  if (o.run_index >= 0 || o.collect || !o.emit_slurm.empty() || !launcher_present()) return nullptr;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  std::shared_ptr<void> handle(static_cast<void*>(&g_layout), [](void*) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized) return;
    if (g_layout.rank == 0 && g_layout.lost) {
      // MPI_Finalize is collective: with a dead rank it may never return. The sweep is finished
      // and written; MPI_Abort ends the job with the sweep's exit status.
      std::printf("sweep: ending the MPI job with MPI_Abort(%d): a lost rank would hold MPI_Finalize\n", g_layout.status);
      std::fflush(stdout);
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, g_layout.status);
    }
    MPI_Finalize();
  });
  MPI_Comm_rank(MPI_COMM_WORLD, &g_layout.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_layout.size);
  if (g_layout.size < 2) return handle;  // one rank: the local sweep
  if (provided < MPI_THREAD_SERIALIZED) {
    if (g_layout.rank == 0)
      std::fprintf(stderr, "sheardem sweep: this MPI gives thread level %d; a sweep over ranks needs "
                           "MPI_THREAD_SERIALIZED (%d)\n", provided, MPI_THREAD_SERIALIZED);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  g_layout.active = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);

  // this node's ranks: the workers among them share its cores and devices
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int local = 0, local_size = 1, lowest = 0;
  MPI_Comm_rank(node, &local);
  MPI_Comm_size(node, &local_size);
  MPI_Allreduce(&g_layout.rank, &lowest, 1, MPI_INT, MPI_MIN, node);
  MPI_Comm_free(&node);
  const bool scheduler_here = lowest == 0;
  const int workers_here = std::max(1, local_size - (scheduler_here ? 1 : 0));
  const int worker_index = local - (scheduler_here ? 1 : 0);  // rank 0 is local rank 0 of its node
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  g_layout.threads = g_layout.rank == 0 ? 1
                     : o.threads > 0    ? o.threads
                                        : std::max(1, std::min(available_cores(), hw / workers_here));
  const int devices = device_count();
  g_layout.device = devices > 0 && g_layout.rank > 0 ? worker_index % devices : -1;
  setenv("KOKKOS_NUM_THREADS", std::to_string(g_layout.threads).c_str(), 1);
  if (g_layout.device >= 0) setenv("KOKKOS_DEVICE_ID", std::to_string(g_layout.device).c_str(), 1);
  setenv("OMP_PROC_BIND", "false", 0);
  return handle;
}

int run_sweep_mpi(const Options& o) {
  const mpi::Layout& layout = g_layout;
  // every rank reads the plan (the same deck, the same folders); they go on only if all could
  std::unique_ptr<Session> session;
  std::string error;
  int bad_input = 0;
  try {
    session = std::make_unique<Session>(o);
  } catch (const DeckError& e) {
    error = e.what();
    bad_input = 1;
  } catch (const std::exception& e) {
    error = e.what();
  }
  int ok = session ? 1 : 0, all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (!all_ok) {
    if (layout.rank != 0) return bad_input ? 2 : 1;  // rank 0 says why
    if (!session) {
      if (bad_input) throw DeckError(error, "");
      throw std::runtime_error(error);
    }
    throw std::runtime_error("another rank could not read the sweep (run it without mpirun to see why)");
  }
  if (layout.rank != 0) {
    if (o.dry_run) return 0;
    return mpi::work(o, session->plan(), layout);
  }
  session->announce(fmt::format("MPI: rank 0 schedules, {} worker rank{} run", layout.size - 1,
                                layout.size == 2 ? "" : "s"));
  if (o.dry_run) {
    session->dry_run_listing();
    return 0;
  }
  try {
    session->lock();
    write_index(session->plan());
  } catch (...) {
    for (int k = 1; k < layout.size; ++k) mpi::send_stop(k);
    throw;
  }
  g_layout.status = mpi::schedule(*session, g_layout);
  return g_layout.status;
}

}  // namespace sheardem::sweep
