// Rank 0 of the MPI sweep (protocol.hpp): the queue of runs not complete, each to the next free
// worker rank; a rank silent for 6 heartbeats is lost and its run goes back to the queue (at most
// 3 tries); when no worker is left the runs not done are named. `schedule` is the loop over the
// steps of `Scheduler`.
#include <fmt/format.h>
#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "sweep/mpi/protocol.hpp"

namespace sheardem::sweep::mpi {

namespace fs = std::filesystem;

namespace {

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
constexpr int kMaxTries = 3;

class Scheduler {
 public:
  Scheduler(Session& session, Layout& layout)
      : session_(session), plan_(session.plan()), layout_(layout), silence_(6.0 * session.options().heartbeat_s),
        workers_(static_cast<std::size_t>(layout.size)), tries_(plan_.runs.size(), 0) {
    const double t0 = now_s();
    for (auto& w : workers_) w.heard = t0;
    for (std::size_t i : session.todo()) queue_.push_back(i);
  }

  // The SIGTERM handler, with the runs in flight as its last word.
  void install_term_handler() {
    in_flight();
    struct sigaction sa {};
    sa.sa_handler = on_sigterm;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, nullptr);
  }

  // runs are queued or running, and some rank is there to run them
  bool going() const { return (!queue_.empty() || count(W::busy) > 0) && alive() > 0; }

  // One message, if one is waiting: ready or done (a heartbeat only says the rank lives).
  bool receive() {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    const int k = st.MPI_SOURCE;
    Worker& w = workers_[std::size_t(k)];
    int bytes = 0;
    MPI_Get_count(&st, MPI_BYTE, &bytes);
    std::vector<char> buf(std::size_t(std::max(bytes, 1)));
    MPI_Recv(buf.data(), bytes, MPI_BYTE, k, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (w.state == W::lost) return true;  // a late word from a rank given up on: ignored
    w.heard = now_s();
    if (st.MPI_TAG == kReady && bytes == int(sizeof(ReadyMsg))) {
      ready(w, buf);
    } else if (st.MPI_TAG == kDone && bytes == int(sizeof(DoneMsg)) && w.state == W::busy) {
      done(k, w, buf);
    }
    return true;
  }

  // The next run to the next free rank, while both last.
  void dispatch() {
    for (int k = 1; k < layout_.size && !queue_.empty(); ++k) {
      Worker& w = workers_[std::size_t(k)];
      if (w.state != W::idle) continue;
      const std::size_t i = queue_.front();
      queue_.pop_front();
      const State s = session_.refresh(i);
      if (s == State::complete) continue;  // finished by an earlier try after all
      ++tries_[i];
      const AssignMsg m{std::int64_t(i), s == State::resume ? 1 : 0};
      MPI_Send(&m, int(sizeof m), MPI_BYTE, k, kAssign, MPI_COMM_WORLD);
      w.state = W::busy;
      w.run = i;
      w.start = now_s();
      session_.started(i, fmt::format("on rank {} ({}, {}{})", k, w.host,
                                      fmt::format("{} thread{}", w.threads, w.threads == 1 ? "" : "s"),
                                      w.device >= 0 ? fmt::format(", device {}", w.device) : ""));
      in_flight();
    }
  }

  // A rank silent for 6 heartbeats is lost; its run goes back to the queue (or is given up).
  void find_lost() {
    const double t = now_s();
    for (int k = 1; k < layout_.size; ++k) {
      Worker& w = workers_[std::size_t(k)];
      if (w.state == W::lost || w.state == W::stopped || t - w.heard <= silence_) continue;
      const bool had_run = w.state == W::busy;
      w.state = W::lost;
      layout_.lost = true;
      if (!had_run) {
        session_.say(fmt::format("sweep: LOST rank {} ({}): silent for {:.1f} s", k, w.host, t - w.heard));
        continue;
      }
      requeue(k, w, t);
      in_flight();
    }
  }

  // The runs still queued when no worker is left: named, and counted as not run.
  void abandon_queue() {
    if (queue_.empty()) return;
    std::string left;
    for (std::size_t i : queue_) {  // piecewise: `" " + std::string` trips g++ 12's -Wrestrict in C++20
      left += ' ';
      left += run_label(plan_, plan_.runs[i]);
    }
    session_.say(fmt::format("sweep: stopped: no worker rank left; not done:{}; the same mpirun again resumes them", left));
    for (std::size_t i : queue_) session_.abandoned(i, "not run: no worker rank left");
  }

  // Stop to every rank not lost.
  void stop_workers() {
    for (int k = 1; k < layout_.size; ++k) {
      Worker& w = workers_[std::size_t(k)];
      if (w.state == W::lost) continue;
      send_stop(k);
      w.state = W::stopped;
    }
  }

 private:
  enum class W { starting, idle, busy, lost, stopped };
  struct Worker {
    W state = W::starting;
    double heard = 0.0, start = 0.0;
    std::size_t run = 0;
    std::string host = "?";
    int threads = 0, device = -1;
  };

  void ready(Worker& w, const std::vector<char>& buf) {
    ReadyMsg m;
    std::memcpy(&m, buf.data(), sizeof m);
    m.host[sizeof(m.host) - 1] = '\0';
    w.host = m.host;
    w.threads = m.threads;
    w.device = m.device;
    w.state = W::idle;
  }

  void done(int k, Worker& w, const std::vector<char>& buf) {
    DoneMsg m;
    std::memcpy(&m, buf.data(), sizeof m);
    const Run& r = plan_.runs[std::size_t(m.run)];
    const bool ok = m.status == 0 && fs::exists(r.dir + "/run.complete");
    session_.finished(std::size_t(m.run), ok, m.wall, Where{"mpi", k, w.host, m.wall},
                      ok ? "" : fmt::format("exit status {} on rank {} ({})", m.status, k, w.host));
    w.state = W::idle;
    in_flight();
  }

  // The run of lost rank k back to the front of the queue, or given up after kMaxTries.
  void requeue(int k, const Worker& w, double t) {
    const std::string label = run_label(plan_, plan_.runs[w.run]);
    if (tries_[w.run] < kMaxTries) {
      queue_.push_front(w.run);
      session_.say(fmt::format("sweep: LOST rank {} ({}) running {}: silent for {:.1f} s; {} goes back to the queue "
                               "(try {} of {} next)",
                               k, w.host, label, t - w.heard, label, tries_[w.run] + 1, kMaxTries));
    } else {
      session_.abandoned(w.run, fmt::format("lost with rank {} ({}) on its try {} of {}: given up", k, w.host,
                                            tries_[w.run], kMaxTries));
    }
  }

  int count(W state) const {
    int n = 0;
    for (int k = 1; k < layout_.size; ++k) n += workers_[std::size_t(k)].state == state;
    return n;
  }
  int alive() const { return layout_.size - 1 - count(W::lost); }

  // The SIGTERM handler's text: the runs in flight now.
  void in_flight() const {
    std::string list;
    for (int k = 1; k < layout_.size; ++k)
      if (workers_[std::size_t(k)].state == W::busy)
        list += fmt::format("  {} on rank {} ({})\n", run_label(plan_, plan_.runs[workers_[std::size_t(k)].run]), k,
                            workers_[std::size_t(k)].host);
    set_term_text(fmt::format(
        "sweep: stopped by a signal (mpirun stops every rank when one dies; `mpirun --enable-recovery` "
        "re-queues a lost rank's run instead); in flight:\n{}sweep: the same mpirun again resumes them from their "
        "checkpoints\n",
        list.empty() ? "  (none)\n" : list));
  }

  Session& session_;
  const Plan& plan_;
  Layout& layout_;
  const double silence_;
  std::vector<Worker> workers_;
  std::deque<std::size_t> queue_;
  std::vector<int> tries_;
};

}  // namespace

void send_stop(int k) {
  const char none = 0;
  MPI_Send(&none, 1, MPI_BYTE, k, kStop, MPI_COMM_WORLD);
}

int schedule(Session& session, Layout& layout) {
  Scheduler s(session, layout);
  s.install_term_handler();
  while (s.going()) {
    if (s.receive()) continue;  // drain the messages before dispatching
    s.dispatch();
    s.find_lost();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  s.abandon_queue();
  s.stop_workers();
  g_term_which.store(-1);
  return session.finish();
}

}  // namespace sheardem::sweep::mpi
