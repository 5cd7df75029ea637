// A worker rank of the MPI sweep (protocol.hpp): a thread of its own makes every MPI call (ready,
// heartbeats, done; it receives assign and stop) while the main thread runs the assigned run in
// this process.
#include <fmt/format.h>
#include <mpi.h>

#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "sweep/mpi/protocol.hpp"

namespace sheardem::sweep::mpi {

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

}  // namespace sheardem::sweep::mpi
