// The local scheduler (child processes of the sheardem executable) and the sweep commands:
// run_sweep and its dispatch, --run I, --collect, --emit-slurm. The bookkeeping they share is
// session.cpp, one run's folder run_folder.cpp.
#include "sweep/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "deck/deck.hpp"
#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
#include "sheardem/config.hpp"
#include "sweep/ensemble.hpp"
#include "sweep/run_folder.hpp"
#include "sweep/session.hpp"

extern char** environ;

namespace sheardem::sweep {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Starts one run; its stdout and stderr go to <dir>/run.log (appended: a resumed run keeps the
// story of the earlier tries). Returns the child's pid.
pid_t launch(const Options& o, const Run& r, bool restart, int threads) {
  const std::vector<std::string> args = child_args(o, r, restart);
  const int fd = prepare_run(o, r, args, threads, "");

  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string_view v(*e);
    if (v.rfind("OMP_NUM_THREADS=", 0) == 0 || v.rfind("OMP_PROC_BIND=", 0) == 0) continue;
    env.emplace_back(v);
  }
  env.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
  env.emplace_back("OMP_PROC_BIND=false");
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);

  // fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a run never outlives its sweep
  // (a sweep that is killed stops its runs, which lose at most one checkpoint interval).
  const int devnull = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {  // the child: async-signal-safe calls only, up to execve
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (devnull >= 0) ::dup2(devnull, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execve(o.executable.c_str(), argv.data(), envp.data());
    const char msg[] = "sheardem sweep: execve of the sheardem executable failed\n";
    if (::write(2, msg, sizeof(msg) - 1) < 0) ::_exit(127);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(fd);
  if (devnull >= 0) ::close(devnull);
  if (pid < 0) throw std::runtime_error(fmt::format("cannot start {}: fork: {}", o.executable, std::strerror(fork_errno)));
  return pid;
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "stopped";
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

// ---- the local scheduler: child processes -------------------------------------------------

namespace {

int run_local(const Options& o) {
  Session session(o);
  const int jobs = o.jobs > 0 ? o.jobs : session.plan().spec.jobs;
  const int threads = o.threads > 0 ? o.threads : std::max(1, available_cores() / jobs);
  session.announce(fmt::format("{} at a time, {} each", jobs, plural(threads, "OpenMP thread")));
  if (o.dry_run) {
    session.dry_run_listing();
    return 0;
  }
  session.lock();
  write_index(session.plan());
  const std::string host = host_name();

  struct Active {
    std::size_t run;
    Clock::time_point start;
  };
  std::map<pid_t, Active> active;
  const std::vector<std::size_t> todo = session.todo();
  std::size_t next = 0;
  while (next < todo.size() || !active.empty()) {
    while (int(active.size()) < jobs && next < todo.size()) {
      const std::size_t i = todo[next++];
      const Run& r = session.plan().runs[i];
      try {
        const pid_t pid = launch(o, r, session.state(i) == State::resume, threads);
        active[pid] = Active{i, Clock::now()};
        session.started(i, "");
      } catch (const std::exception& e) {
        session.abandoned(i, fmt::format("not started: {}", e.what()));
      }
    }
    if (active.empty()) continue;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("sweep: waitpid: {}", std::strerror(errno)));
    }
    const auto it = active.find(pid);
    if (it == active.end()) continue;  // not one of ours
    const std::size_t i = it->second.run;
    const double wall = seconds_since(it->second.start);
    active.erase(it);
    const Run& r = session.plan().runs[i];
    const bool exited0 = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const bool ok = exited0 && exists(r.dir + "/run.complete");
    session.finished(i, ok, wall, Where{"local", -1, host, wall},
                     ok ? "" : exit_text(status) + (exited0 ? " but no run.complete" : ""));
  }
  return session.finish();
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int run_one(const Options& o) {
  Session session(o);
  const auto n = long(session.plan().runs.size());
  if (o.run_index < 0 || o.run_index >= n)
    throw DeckError(fmt::format("--run {}: out of range; allowed: 0 <= I <= {} (the sweep has {} runs: `sheardem sweep "
                                "{} --dry-run` lists them)",
                                o.run_index, n - 1, n, o.deck_path),
                    "");
  const std::size_t i = std::size_t(o.run_index);
  const Run& r = session.plan().runs[i];
  const std::string label = run_label(session.plan(), r);
  if (o.dry_run) {
    session.say(fmt::format("sweep: run {} is {} ({})", i, label, state_name(session.state(i))));
    return 0;
  }
  if (session.state(i) == State::complete) {
    session.say(fmt::format("sweep: run {} {} is complete: nothing to do", i, label));
    return 0;
  }
  session.refresh(i);  // what the folder holds now
  const int threads = o.threads > 0 ? o.threads : available_cores();
  session.started(i, fmt::format("in this process ({})", plural(threads, "thread")));
  const auto t = Clock::now();
  const int status = run_in_process(o, r, session.state(i) == State::resume, threads, "--run");
  const double wall = seconds_since(t);
  const bool ok = status == 0 && exists(r.dir + "/run.complete");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  session.finished(i, ok, wall, Where{task ? "task" : "run", -1, host_name(), wall},
                   ok ? "" : fmt::format("exit status {}", status));
  // the point's ensemble is written by whichever task completes it last (atomically); the index
  // by --collect, which sees every task's folder
  return ok ? 0 : 1;
}

int collect(const Options& o) {
  Session session(o);
  session.announce("collecting: no run started");
  if (o.dry_run) {
    session.dry_run_listing();
    return 0;
  }
  session.lock();
  int missing = 0;
  for (std::size_t i = 0; i < session.plan().runs.size(); ++i)
    if (session.state(i) != State::complete) {
      ++missing;
      session.say(fmt::format("sweep: not complete: run {} {} ({})", i, run_label(session.plan(), session.plan().runs[i]),
                              state_name(session.state(i))));
    }
  const int rc = session.finish();
  if (missing > 0)
    session.say(fmt::format("sweep: {} of {} not complete; run them (`--run I`, or the sweep) and collect again",
                            plural(missing, "run"), session.plan().runs.size()));
  return missing > 0 ? 1 : rc;
}

int emit_slurm(const Options& o) {
  Session session(o);
  const Plan& plan = session.plan();
  const std::size_t n = plan.runs.size();
  const std::string exe = fs::canonical(o.executable).string();
  const std::string deck = fs::absolute(o.deck_path).lexically_normal().string();
  const std::string out = fs::absolute(plan.out).lexically_normal().string();
  const int threads = o.threads > 0 ? o.threads : 1;
  std::string sets;
  for (const auto& s : o.overrides) sets += " --set " + shell_quote(s);
  std::string text = fmt::format(
      "#!/bin/bash\n"
      "# Slurm job array of a sheardem sweep: one array task per (point, seed) run, in-process.\n"
      "# Written by: sheardem sweep {deck}{sets} --out {out} --emit-slurm ...\n"
      "# Submit: sbatch THIS_FILE; when every task has ended, collect the ensembles and sweep.h5:\n"
      "#   sbatch --dependency=afterany:<job id> --wrap '{exe} sweep {deck}{sets} --out {out} --collect'\n"
      "# A task whose run is complete does nothing; a checkpointed one resumes: resubmitting the\n"
      "# array (or `--array=I,J`) after a failure or a time limit finishes what is left.\n"
      "#SBATCH --job-name=sheardem-sweep\n"
      "#SBATCH --array=0-{last}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task={threads}\n"
      "#SBATCH --output={out}/slurm-%A_%a.out\n",
      fmt::arg("deck", shell_quote(deck)), fmt::arg("sets", sets), fmt::arg("out", shell_quote(out)),
      fmt::arg("exe", shell_quote(exe)), fmt::arg("last", n - 1), fmt::arg("threads", threads));
  for (const auto& opt : o.slurm_options) text += "#SBATCH " + opt + "\n";
  text += "#\n# runs (array index: point/seed):\n";
  for (std::size_t i = 0; i < n; ++i) text += fmt::format("#   {:>4}: {}\n", i, run_label(plan, plan.runs[i]));
  text += fmt::format(
      "set -euo pipefail\n"
      "export OMP_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-{threads}}} OMP_PROC_BIND=false\n"
      "exec {exe} sweep {deck}{sets} --out {out} --threads-per-run \"$OMP_NUM_THREADS\" --run \"$SLURM_ARRAY_TASK_ID\"\n",
      fmt::arg("deck", shell_quote(deck)), fmt::arg("sets", sets), fmt::arg("out", shell_quote(out)),
      fmt::arg("exe", shell_quote(exe)), fmt::arg("threads", threads));
  io::write_text_atomically(o.emit_slurm, text);
  ::chmod(o.emit_slurm.c_str(), 0755);
  session.say(fmt::format("sweep: wrote {}: a Slurm array of {} (0-{}), {} each; then `sheardem sweep ... --collect`",
                          o.emit_slurm, plural(int(n), "task"), n - 1, plural(threads, "thread")));
  return 0;
}

std::shared_ptr<void> before_kokkos(const Options& o) {
  if (o.run_index >= 0) {  // one run in this process (a Slurm array task) with the threads asked for
    setenv("KOKKOS_NUM_THREADS", std::to_string(o.threads > 0 ? o.threads : available_cores()).c_str(), 1);
    setenv("OMP_PROC_BIND", "false", 0);
    return nullptr;
  }
  return mpi_prepare(o);
}

int run_sweep(const Options& o) {
  if (!o.emit_slurm.empty()) return emit_slurm(o);
  if (o.collect) return collect(o);
  if (o.run_index >= 0) return run_one(o);
  if (mpi_launched()) return run_sweep_mpi(o);
  return run_local(o);
}

#ifndef SHEARDEM_ENABLE_MPI
// A build without MPI: a launch under mpirun with several ranks is refused (every rank would
// run the whole sweep); one rank is an ordinary local sweep.
bool mpi_launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    const char* e = std::getenv(v);
    if (e != nullptr && std::atoi(e) > 1)
      throw std::runtime_error(fmt::format("this sheardem was built without MPI ({}={}): run `sheardem sweep` without "
                                           "mpirun, or build with MPI (Debian: libopenmpi-dev; docs/scale-out.md)",
                                           v, e));
  }
  return false;
}
std::shared_ptr<void> mpi_prepare(const Options&) { return nullptr; }
int run_sweep_mpi(const Options&) { return 1; }
#endif

}  // namespace sheardem::sweep
