// `mpirun -np R sheardem sweep DECK` (docs/scale-out.md): rank 0 schedules the sweep's runs over
// ranks 1..R-1, the next run to the next free rank; each worker runs its run in its own process
// (through Options::in_process) on its own device with its share of the node's cores. Rank 0 owns
// every shared file (sweep.h5, the ensembles, run.where); a worker writes only its run's folder.
//
// Messages (all small, MPI_BYTE): worker -> 0: ready (host, threads, device), heartbeat, done
// (run, status, wall); 0 -> worker: assign (run, restart), stop. A worker's heartbeat comes from a
// thread of its own that makes every MPI call of the worker after MPI_Init (MPI_THREAD_SERIALIZED),
// while the run computes on the main thread (where Kokkos was initialised). Rank 0 never blocks on
// a worker: it polls (MPI_Iprobe) and calls a worker lost after 6 heartbeats of silence; its run
// goes back to the queue (at most 3 tries), and when no worker is left the sweep stops naming the
// runs not done. Under Open MPI that needs `mpirun --enable-recovery` (else mpirun itself stops
// every rank when one dies; rank 0 then names the runs in flight, and a second mpirun resumes).
#include <fmt/format.h>
#include <Kokkos_Macros.hpp>
#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#if defined(KOKKOS_ENABLE_CUDA)
#include <cuda_runtime_api.h>
#elif defined(KOKKOS_ENABLE_HIP)
#include <hip/hip_runtime_api.h>
#endif

#include "deck/deck.hpp"
#include "sweep/session.hpp"

namespace sheardem::sweep {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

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
Layout g_layout;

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

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

// ---- rank 0's last word when mpirun stops it -----------------------------------------------
// Without --enable-recovery, Open MPI's mpirun stops every rank with SIGTERM when one dies. The
// handler writes a message prepared in advance (async-signal-safe: write(2) of a stable buffer).
char g_term_text[2][8192];
std::atomic<int> g_term_which{-1};

void on_sigterm(int) {
  const int w = g_term_which.load();
  if (w >= 0) {
    const char* t = g_term_text[w];
    std::size_t n = 0;
    while (n < sizeof(g_term_text[0]) && t[n] != '\0') ++n;
    if (::write(1, t, n) < 0) _exit(143);
  }
  _exit(143);
}

void set_term_text(const std::string& text) {
  const int w = g_term_which.load() == 0 ? 1 : 0;
  std::snprintf(g_term_text[w], sizeof(g_term_text[w]), "%s", text.c_str());
  g_term_which.store(w);
}

// ---- rank 0 ------------------------------------------------------------------------------
int schedule(Session& session, int size) {
  const Options& o = session.options();
  const Plan& plan = session.plan();
  const double silence = 6.0 * o.heartbeat_s;
  enum class W { starting, idle, busy, lost, stopped };
  struct Worker {
    W state = W::starting;
    double heard = 0.0, start = 0.0;
    std::size_t run = 0;
    std::string host = "?";
    int threads = 0, device = -1;
  };
  std::vector<Worker> workers(static_cast<std::size_t>(size));
  const double t0 = now_s();
  for (auto& w : workers) w.heard = t0;

  std::deque<std::size_t> queue;
  for (std::size_t i : session.todo()) queue.push_back(i);
  std::vector<int> tries(plan.runs.size(), 0);
  constexpr int kMaxTries = 3;

  auto in_flight = [&]() {
    std::string list;
    for (int k = 1; k < size; ++k)
      if (workers[std::size_t(k)].state == W::busy)
        list += fmt::format("  {} on rank {} ({})\n", run_label(plan, plan.runs[workers[std::size_t(k)].run]), k,
                            workers[std::size_t(k)].host);
    set_term_text(fmt::format(
        "sweep: stopped by a signal (mpirun stops every rank when one dies; `mpirun --enable-recovery` "
        "re-queues a lost rank's run instead); in flight:\n{}sweep: the same mpirun again resumes them from their "
        "checkpoints\n",
        list.empty() ? "  (none)\n" : list));
  };
  in_flight();
  struct sigaction sa {};
  sa.sa_handler = on_sigterm;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);

  auto alive = [&]() {
    int n = 0;
    for (int k = 1; k < size; ++k) n += workers[std::size_t(k)].state != W::lost;
    return n;
  };
  auto busy = [&]() {
    int n = 0;
    for (int k = 1; k < size; ++k) n += workers[std::size_t(k)].state == W::busy;
    return n;
  };

  while ((!queue.empty() || busy() > 0) && alive() > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      const int k = st.MPI_SOURCE;
      Worker& w = workers[std::size_t(k)];
      int bytes = 0;
      MPI_Get_count(&st, MPI_BYTE, &bytes);
      std::vector<char> buf(std::size_t(std::max(bytes, 1)));
      MPI_Recv(buf.data(), bytes, MPI_BYTE, k, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (w.state == W::lost) continue;  // a late word from a rank given up on: ignored
      w.heard = now_s();
      if (st.MPI_TAG == kReady && bytes == int(sizeof(ReadyMsg))) {
        ReadyMsg m;
        std::memcpy(&m, buf.data(), sizeof m);
        m.host[sizeof(m.host) - 1] = '\0';
        w.host = m.host;
        w.threads = m.threads;
        w.device = m.device;
        w.state = W::idle;
      } else if (st.MPI_TAG == kDone && bytes == int(sizeof(DoneMsg)) && w.state == W::busy) {
        DoneMsg m;
        std::memcpy(&m, buf.data(), sizeof m);
        const Run& r = plan.runs[std::size_t(m.run)];
        const bool ok = m.status == 0 && fs::exists(r.dir + "/run.complete");
        session.finished(std::size_t(m.run), ok, m.wall, Where{"mpi", k, w.host, m.wall},
                         ok ? "" : fmt::format("exit status {} on rank {} ({})", m.status, k, w.host));
        w.state = W::idle;
        in_flight();
      }
      continue;  // drain the messages before dispatching
    }
    // dispatch: the next run to the next free rank
    for (int k = 1; k < size && !queue.empty(); ++k) {
      Worker& w = workers[std::size_t(k)];
      if (w.state != W::idle) continue;
      const std::size_t i = queue.front();
      queue.pop_front();
      const State s = session.refresh(i);
      if (s == State::complete) continue;  // finished by an earlier try after all
      ++tries[i];
      const AssignMsg m{std::int64_t(i), s == State::resume ? 1 : 0};
      MPI_Send(&m, int(sizeof m), MPI_BYTE, k, kAssign, MPI_COMM_WORLD);
      w.state = W::busy;
      w.run = i;
      w.start = now_s();
      session.started(i, fmt::format("on rank {} ({}, {}{})", k, w.host,
                                     fmt::format("{} thread{}", w.threads, w.threads == 1 ? "" : "s"),
                                     w.device >= 0 ? fmt::format(", device {}", w.device) : ""));
      in_flight();
    }
    // a rank silent for 6 heartbeats is lost; its run goes back to the queue
    const double t = now_s();
    for (int k = 1; k < size; ++k) {
      Worker& w = workers[std::size_t(k)];
      if (w.state == W::lost || w.state == W::stopped || t - w.heard <= silence) continue;
      const bool had_run = w.state == W::busy;
      w.state = W::lost;
      g_layout.lost = true;
      if (!had_run) {
        session.say(fmt::format("sweep: LOST rank {} ({}): silent for {:.1f} s", k, w.host, t - w.heard));
        continue;
      }
      const std::string label = run_label(plan, plan.runs[w.run]);
      if (tries[w.run] < kMaxTries) {
        queue.push_front(w.run);
        session.say(fmt::format("sweep: LOST rank {} ({}) running {}: silent for {:.1f} s; {} goes back to the queue "
                                "(try {} of {} next)",
                                k, w.host, label, t - w.heard, label, tries[w.run] + 1, kMaxTries));
      } else {
        session.abandoned(w.run, fmt::format("lost with rank {} ({}) on its try {} of {}: given up", k, w.host,
                                             tries[w.run], kMaxTries));
      }
      in_flight();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!queue.empty()) {
    std::string left;
    for (std::size_t i : queue) {  // piecewise: `" " + std::string` trips g++ 12's -Wrestrict in C++20
      left += ' ';
      left += run_label(plan, plan.runs[i]);
    }
    session.say(fmt::format("sweep: stopped: no worker rank left; not done:{}; the same mpirun again resumes them", left));
    for (std::size_t i : queue) session.abandoned(i, "not run: no worker rank left");
  }
  for (int k = 1; k < size; ++k) {
    Worker& w = workers[std::size_t(k)];
    if (w.state == W::lost) continue;
    const char none = 0;
    MPI_Send(&none, 1, MPI_BYTE, k, kStop, MPI_COMM_WORLD);
    w.state = W::stopped;
  }
  g_term_which.store(-1);
  return session.finish();
}

// ---- a worker -------------------------------------------------------------------------------
int work(const Options& o, const Plan& plan, const Layout& layout) {
  std::mutex m;
  std::condition_variable cv;
  bool have_job = false, stop = false, have_result = false;
  AssignMsg job{};
  DoneMsg result{};

  std::thread comm([&] {  // every MPI call of this rank from here on
    ReadyMsg ready{};
    std::snprintf(ready.host, sizeof ready.host, "%s", host_name().c_str());
    ready.threads = layout.threads;
    ready.device = layout.device;
    MPI_Send(&ready, int(sizeof ready), MPI_BYTE, 0, kReady, MPI_COMM_WORLD);
    double last = now_s();
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        if (st.MPI_TAG == kAssign) {
          AssignMsg a;
          MPI_Recv(&a, int(sizeof a), MPI_BYTE, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          std::lock_guard<std::mutex> g(m);
          job = a;
          have_job = true;
          cv.notify_all();
        } else {
          char none;
          MPI_Recv(&none, 1, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          std::lock_guard<std::mutex> g(m);
          stop = true;
          cv.notify_all();
          return;
        }
      }
      {
        std::unique_lock<std::mutex> g(m);
        if (have_result) {
          const DoneMsg d = result;
          have_result = false;
          g.unlock();
          MPI_Send(&d, int(sizeof d), MPI_BYTE, 0, kDone, MPI_COMM_WORLD);
          last = now_s();
        }
      }
      if (now_s() - last >= o.heartbeat_s) {
        const char beat = 0;
        MPI_Send(&beat, 1, MPI_BYTE, 0, kHeartbeat, MPI_COMM_WORLD);
        last = now_s();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });

  for (;;) {
    AssignMsg a;
    {
      std::unique_lock<std::mutex> g(m);
      cv.wait(g, [&] { return have_job || stop; });
      if (stop) break;
      a = job;
      have_job = false;
    }
    const Run& r = plan.runs[std::size_t(a.run)];
    const auto t = Clock::now();
    int status = 1;
    try {
      status = run_in_process(o, r, a.restart != 0, layout.threads, fmt::format("rank {}", layout.rank));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sheardem sweep (rank %d): %s: %s\n", layout.rank, run_label(plan, r).c_str(), e.what());
    }
    std::lock_guard<std::mutex> g(m);
    result = DoneMsg{a.run, status, std::chrono::duration<double>(Clock::now() - t).count()};
    have_result = true;
  }
  comm.join();
  return 0;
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
  const Layout& layout = g_layout;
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
    return work(o, session->plan(), layout);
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
    for (int k = 1; k < layout.size; ++k) {
      const char none = 0;
      MPI_Send(&none, 1, MPI_BYTE, k, kStop, MPI_COMM_WORLD);
    }
    throw;
  }
  g_layout.status = schedule(*session, layout.size);
  return g_layout.status;
}

}  // namespace sheardem::sweep
