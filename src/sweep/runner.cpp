#include "sweep/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/file.h>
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
#include "sheardem/config.hpp"
#include "sweep/ensemble.hpp"

extern char** environ;

namespace sheardem::sweep {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// First differing line of two texts, for the stale-folder message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string lx, ly;
  for (int line = 1;; ++line) {
    const bool gx = bool(std::getline(x, lx)), gy = bool(std::getline(y, ly));
    if (!gx && !gy) return "";
    if (!gx || !gy || lx != ly)
      return fmt::format("line {}: '{}' here, '{}' in this sweep", line, gx ? lx : "(end)", gy ? ly : "(end)");
  }
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? int(n) : 1;
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::tm tm{};
  localtime_r(&t, &tm);
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string run_deck_path(const Run& r) { return r.dir + "/sweep_point.toml"; }

std::vector<std::string> child_args(const Options& o, const Run& r, bool restart) {
  std::vector<std::string> args = {o.executable, "run", run_deck_path(r), "--out", r.dir, "--quiet"};
  if (restart) args.emplace_back("--restart");
  return args;
}

// Starts one run; its stdout and stderr go to <dir>/run.log (appended: a resumed run keeps the
// story of the earlier tries). Returns the child's pid.
pid_t launch(const Options& o, const Run& r, bool restart, int threads) {
  fs::create_directories(r.dir);
  io::write_text_atomically(run_deck_path(r), r.resolved);
  const std::vector<std::string> args = child_args(o, r, restart);
  const std::string log = r.dir + "/run.log";
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", log, std::strerror(errno)));
  std::error_code ec;
  const fs::path real = fs::read_symlink(o.executable, ec);  // /proc/self/exe: name the binary too
  const std::string header =
      fmt::format("# sheardem sweep {}: OMP_NUM_THREADS={} OMP_PROC_BIND=false {}{}\n", now_text(), threads,
                  fmt::join(args, " "), ec ? "" : fmt::format(" ({} = {})", o.executable, real.string()));
  if (::write(fd, header.data(), header.size()) < 0) {
    // the header is a courtesy; the run's own output follows anyway
  }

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

// The last `n` non-empty lines of a log, indented, for a failure message.
std::string log_tail(const std::string& path, std::size_t n) {
  std::istringstream in(read_file(path));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) out += "    | " + lines[i] + "\n";
  return out;
}

bool point_complete(const Plan& plan, std::size_t point) {
  for (const auto& r : plan.runs)
    if (r.point == point && !exists(r.dir + "/run.complete")) return false;
  return true;
}

void say(const std::string& line) {
  std::fputs(line.c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

}  // namespace

const char* state_name(State s) {
  switch (s) {
    case State::complete: return "complete";
    case State::resume: return "resume";
    case State::fresh: return "new";
  }
  return "?";
}

State run_state(const Run& r) {
  const std::string resolved = r.dir + "/deck.resolved.toml";
  if (exists(resolved)) {
    std::string theirs;
    try {
      Params q = parse_deck(read_file(resolved), resolved);
      q.output.dir = r.params.output.dir;  // the same folder, however it was spelt
      q.source = r.params.source;
      theirs = resolved_toml(q);
    } catch (const DeckError& e) {
      theirs = std::string("(unreadable: ") + e.what() + ")";
    }
    if (theirs != r.resolved)
      throw DeckError(fmt::format("{}: this folder holds a run of another deck ({}); the sweep does not overwrite "
                                  "it: delete the folder, or give the sweep another output folder (--out)",
                                  r.dir, first_difference(theirs, r.resolved)),
                      "");
  }
  if (exists(r.dir + "/run.complete")) return State::complete;
  if (exists(r.dir + "/checkpoint.h5") || exists(r.dir + "/checkpoint.h5.prev")) return State::resume;
  return State::fresh;
}

std::string run_label(const Plan& plan, const Run& r) {
  return fmt::format("{}/seed{}", plan.points[r.point].name, r.seed);
}

std::string ensemble_path(const Plan& plan, std::size_t point) {
  for (const auto& r : plan.runs)
    if (r.point == point)
      return r.params.spectrum.enabled ? plan.point_dir(point) + "/" + r.params.spectrum.file : "";
  return "";
}

bool write_point_ensemble(const Plan& plan, std::size_t point) {
  const std::string out = ensemble_path(plan, point);
  if (out.empty() || !point_complete(plan, point)) return false;
  std::vector<std::string> files;
  std::vector<std::uint64_t> seeds;
  for (const auto& r : plan.runs) {
    if (r.point != point) continue;
    const std::string f = r.dir + "/" + r.params.spectrum.file;
    if (!exists(f)) return false;  // no samples in the strain window
    files.push_back(f);
    seeds.push_back(r.seed);
  }
  fs::create_directories(fs::path(out).parent_path());
  write_seed_ensemble(files, seeds, out);
  return true;
}

void write_index(const Plan& plan) {
  const std::size_t np = plan.points.size(), nk = plan.spec.parameters.size();
  std::vector<double> values;
  std::vector<std::int64_t> complete(np, 0), ensemble(np, 0);
  std::vector<std::string> keys, dirs;
  for (const auto& par : plan.spec.parameters) keys.push_back(par.key);
  for (std::size_t p = 0; p < np; ++p) {
    dirs.push_back(plan.points[p].name);
    for (std::size_t k = 0; k < nk; ++k) values.push_back(plan.spec.parameters[k].values[plan.points[p].index[k]].number);
  }
  for (const auto& r : plan.runs)
    if (exists(r.dir + "/run.complete")) ++complete[r.point];
  for (std::size_t p = 0; p < np; ++p) {
    const std::string e = ensemble_path(plan, p);
    ensemble[p] = complete[p] == std::int64_t(plan.seeds.size()) && !e.empty() && exists(e) ? 1 : 0;
  }
  fs::create_directories(plan.out);
  io::write_hdf5_atomically(plan.out + "/sweep.h5", [&](io::H5File& f) {
    f.write_attr("/", "format", "sheardem-sweep");
    f.write_attr("/", "format_version", std::int64_t(1));
    f.write_attr("/", "writer", std::string("sheardem ") + SHEARDEM_VERSION);
    f.write_attr("/", "parameters", fmt::format("{}", fmt::join(keys, ",")));
    f.write_attr("/", "point_dirs", fmt::format("{}", fmt::join(dirs, ",")));
    f.write_attr("/", "seeds", fmt::format("{}", fmt::join(plan.seeds, ",")));
    f.write_attr("/", "deck", plan.deck_text);
    f.write_attr("/", "n_points", std::int64_t(np));
    f.write_attr("/", "n_seeds", std::int64_t(plan.seeds.size()));
    f.write_2d("/points/values", values, np, nk);
    f.write_1d("/points/complete_seeds", complete);
    f.write_1d("/points/ensemble", ensemble);
  });
}

int run_sweep(const Options& o) {
  const auto t0 = Clock::now();
  const Plan plan = make_plan(o.deck_path, o.overrides, o.out);
  const int jobs = o.jobs > 0 ? o.jobs : plan.spec.jobs;
  const int threads = std::max(1, available_cores() / jobs);

  std::vector<State> state;
  int n_complete = 0, n_resume = 0;
  for (const auto& r : plan.runs) {
    state.push_back(run_state(r));  // throws on a stale folder, before anything runs
    n_complete += state.back() == State::complete;
    n_resume += state.back() == State::resume;
  }
  const int n_runs = int(plan.runs.size());
  say(fmt::format("sweep: {} point{} x {} seed{} = {} runs ({} complete, {} to resume, {} new); {} at a time, {} "
                  "OpenMP thread{} each; output in {}/",
                  plan.points.size(), plan.points.size() == 1 ? "" : "s", plan.seeds.size(),
                  plan.seeds.size() == 1 ? "" : "s", n_runs, n_complete, n_resume, n_runs - n_complete - n_resume,
                  jobs, threads, threads == 1 ? "" : "s", plan.out));
  if (o.dry_run) {
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const Run& r = plan.runs[i];
      say(fmt::format("  {:<40} {:<8} {}", run_label(plan, r), state_name(state[i]),
                      state[i] == State::complete
                          ? std::string("(skipped)")
                          : fmt::format("{}", fmt::join(child_args(o, r, state[i] == State::resume), " "))));
    }
    say("sweep: dry run: nothing started, nothing written");
    return 0;
  }

  // One sweep at a time per folder: a second one would start the same runs again.
  fs::create_directories(plan.out);
  const std::string lock = plan.out + "/.sweep.lock";
  const int lock_fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0 || ::flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error(fmt::format("{}: another sheardem sweep is running in {}/ (or the lock cannot be "
                                         "taken: {}); wait for it to finish",
                                         lock, plan.out, std::strerror(errno)));
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }
  } unlock{lock_fd};

  write_index(plan);
  std::vector<bool> ensemble_tried(plan.points.size(), false);
  int failed = 0, done = 0, succeeded = 0, ensembles = 0, ensemble_failures = 0;
  auto try_ensemble = [&](std::size_t point) {
    if (ensemble_tried[point] || !point_complete(plan, point)) return;
    ensemble_tried[point] = true;
    try {
      if (write_point_ensemble(plan, point)) {
        ++ensembles;
        if (!o.quiet)
          say(fmt::format("sweep: ensemble {} over {} seed{}", ensemble_path(plan, point), plan.seeds.size(),
                          plan.seeds.size() == 1 ? "" : "s"));
      }
    } catch (const std::exception& e) {
      ++ensemble_failures;
      say(fmt::format("sweep: FAILED ensemble of {}: {}", plan.points[point].name, e.what()));
    }
  };

  struct Active {
    std::size_t run;
    Clock::time_point start;
  };
  std::map<pid_t, Active> active;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (state[i] != State::complete) todo.push_back(i);
  std::size_t next = 0;
  int started = 0;
  const int n_todo = int(todo.size());
  while (next < todo.size() || !active.empty()) {
    while (int(active.size()) < jobs && next < todo.size()) {
      const std::size_t i = todo[next++];
      const Run& r = plan.runs[i];
      ++started;
      try {
        const pid_t pid = launch(o, r, state[i] == State::resume, threads);
        active[pid] = Active{i, Clock::now()};
        if (!o.quiet)
          say(fmt::format("sweep: start  {:<40} ({}) [{}/{}]", run_label(plan, r), state_name(state[i]), started,
                          n_todo));
      } catch (const std::exception& e) {
        ++failed;
        say(fmt::format("sweep: FAILED {:<40} not started: {}", run_label(plan, r), e.what()));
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
    const Run& r = plan.runs[it->second.run];
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    active.erase(it);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && exists(r.dir + "/run.complete");
    ++done;
    if (ok) {
      ++succeeded;
      if (!o.quiet) say(fmt::format("sweep: done   {:<40} in {:.1f} s [{}/{}]", run_label(plan, r), wall, done, n_todo));
    } else {
      ++failed;
      say(fmt::format("sweep: FAILED {:<40} after {:.1f} s: {}{}; see {}/run.log\n{}", run_label(plan, r), wall,
                      exit_text(status),
                      WIFEXITED(status) && WEXITSTATUS(status) == 0 ? " but no run.complete" : "", r.dir,
                      log_tail(r.dir + "/run.log", 3)));
    }
    try_ensemble(r.point);
    write_index(plan);
  }
  for (std::size_t p = 0; p < plan.points.size(); ++p) try_ensemble(p);  // points complete from before
  write_index(plan);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  say(fmt::format("sweep: finished in {:.1f} s: {} run{} done, {} failed, {} already complete, {} ensemble{} "
                  "written{}; index {}/sweep.h5",
                  wall, succeeded, succeeded == 1 ? "" : "s", failed, n_complete, ensembles, ensembles == 1 ? "" : "s",
                  ensemble_failures > 0 ? fmt::format(", {} ensemble{} failed", ensemble_failures,
                                                      ensemble_failures == 1 ? "" : "s")
                                        : "",
                  plan.out));
  return failed + ensemble_failures > 0 ? 1 : 0;
}

}  // namespace sheardem::sweep
