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
#include "sweep/session.hpp"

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

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::tm tm{};
  localtime_r(&t, &tm);
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

// The first line of every start in a run's run.log.
std::string log_header(const Options& o, const std::vector<std::string>& args, int threads, const std::string& how) {
  std::error_code ec;
  const fs::path real = fs::read_symlink(o.executable, ec);  // /proc/self/exe: name the binary too
  return fmt::format("# sheardem sweep {}: {}OMP_NUM_THREADS={} OMP_PROC_BIND=false {}{}\n", now_text(), how, threads,
                     fmt::join(args, " "), ec ? "" : fmt::format(" ({} = {})", o.executable, real.string()));
}

std::string run_deck_path(const Run& r) { return r.dir + "/sweep_point.toml"; }

// What every start of a run does, as a child or in-process: its folder, its deck file, and its
// run.log opened for appending with the `# sheardem sweep` header line. Returns the log's fd.
int prepare_run(const Options& o, const Run& r, const std::vector<std::string>& args, int threads,
                const std::string& how) {
  fs::create_directories(r.dir);
  io::write_text_atomically(run_deck_path(r), r.resolved);
  const std::string log = r.dir + "/run.log";
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", log, std::strerror(errno)));
  const std::string header = log_header(o, args, threads, how);
  if (::write(fd, header.data(), header.size()) < 0) {
    // the header is a courtesy; the run's own output follows anyway
  }
  return fd;
}

// A per-run lock (<dir>/.run.lock) around an in-process run: two processes never run one folder
// (two array tasks of one index, a rank wrongly given up on and the rank its run went to).
struct RunLock {
  int fd = -1;
  explicit RunLock(const Run& r) {
    fs::create_directories(r.dir);
    const std::string path = r.dir + "/.run.lock";
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0 || ::flock(fd, LOCK_EX | LOCK_NB) != 0)
      throw std::runtime_error(fmt::format("{}: another sheardem is running this run (or the lock cannot be taken: {})",
                                           path, std::strerror(errno)));
  }
  ~RunLock() {
    if (fd >= 0) ::close(fd);
  }
};



std::vector<std::string> child_args(const Options& o, const Run& r, bool restart) {
  std::vector<std::string> args = {o.executable, "run", run_deck_path(r), "--out", r.dir, "--quiet"};
  if (restart) args.emplace_back("--restart");
  return args;
}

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

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string plural(int n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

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
    io::write_format_attrs(f, "sheardem-sweep", 2);
    f.write_attr("/", "parameters", fmt::format("{}", fmt::join(keys, ",")));
    f.write_attr("/", "point_dirs", fmt::format("{}", fmt::join(dirs, ",")));
    f.write_attr("/", "seeds", fmt::format("{}", fmt::join(plan.seeds, ",")));
    f.write_attr("/", "deck", plan.deck_text);
    f.write_attr("/", "n_points", std::int64_t(np));
    f.write_attr("/", "n_seeds", std::int64_t(plan.seeds.size()));
    f.write_2d("/points/values", values, np, nk);
    f.write_1d("/points/complete_seeds", complete);
    f.write_1d("/points/ensemble", ensemble);
    // per run, plan order (point-major, seeds inner): where and how it ran
    std::vector<std::int64_t> point, seed, done, rank;
    std::vector<double> wall;
    std::vector<std::string> dir, host, how;
    for (const auto& r : plan.runs) {
      const Where w = read_where(r);
      point.push_back(std::int64_t(r.point));
      seed.push_back(std::int64_t(r.seed));
      done.push_back(exists(r.dir + "/run.complete") ? 1 : 0);
      rank.push_back(w.rank);
      wall.push_back(w.how.empty() ? std::nan("") : w.wall_s);
      dir.push_back(fs::path(r.dir).lexically_relative(plan.out).string());
      host.push_back(w.host);
      how.push_back(w.how);
    }
    f.write_1d("/runs/point", point);
    f.write_1d("/runs/seed", seed);
    f.write_1d("/runs/complete", done);
    f.write_1d("/runs/rank", rank);
    f.write_1d("/runs/wall_s", wall);
    f.write_strings("/runs/dir", dir);
    f.write_strings("/runs/host", host);
    f.write_strings("/runs/how", how);
  });
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? int(n) : 1;
}

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "?";
  return buf;
}

void write_where(const Run& r, const Where& w) {
  io::write_text_atomically(r.dir + "/run.where", fmt::format("how {}\nrank {}\nhost {}\nwall_s {:.3f}\n", w.how,
                                                              w.rank, w.host, w.wall_s));
}

Where read_where(const Run& r) {
  std::istringstream in(read_file(r.dir + "/run.where"));
  Where got;
  bool ok = false;
  for (std::string name; in >> name;) {
    if (name == "how") ok = bool(in >> got.how);
    else if (name == "rank") in >> got.rank;
    else if (name == "host") in >> got.host;
    else if (name == "wall_s") in >> got.wall_s;
    else break;
  }
  return ok ? got : Where{};
}

int run_in_process(const Options& o, const Run& r, bool restart, int threads, const std::string& how) {
  if (!o.in_process) throw std::logic_error("sweep: no in-process runner set");
  RunLock lock(r);
  std::vector<std::string> args = child_args(o, r, restart);
  args[0] = "(in process)";
  const int fd = prepare_run(o, r, args, threads, how + " ");
  // stdout and stderr of the run into its log, as a child's; restored afterwards
  std::fflush(stdout);
  std::fflush(stderr);
  const int saved_out = ::dup(1), saved_err = ::dup(2);
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a run killed midway leaves its lines so far, as a child's does
  int status = 1;
  try {
    status = o.in_process(r, restart);  // maps its failures to exit statuses itself (cli/guarded.hpp)
  } catch (...) {
    std::fputs("sheardem sweep: the run threw an exception that is not a std::exception\n", stderr);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(saved_out, 1);
  ::dup2(saved_err, 2);
  ::close(saved_out);
  ::close(saved_err);
  return status;
}

// ---- Session ----------------------------------------------------------------------------------

Session::Session(const Options& o) : o_(o), plan_(make_plan(o.deck_path, o.overrides, o.out)) {
  t0_ = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  for (const auto& r : plan_.runs) {
    state_.push_back(run_state(r));  // throws on a stale folder, before anything runs
    n_complete_ += state_.back() == State::complete;
  }
  n_todo_ = int(plan_.runs.size()) - n_complete_;
  ensemble_tried_.assign(plan_.points.size(), false);
}

Session::~Session() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void Session::say(const std::string& line) const {
  std::fputs(line.c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

State Session::refresh(std::size_t run) { return state_[run] = run_state(plan_.runs[run]); }

std::vector<std::size_t> Session::todo() const {
  std::vector<std::size_t> t;
  for (std::size_t i = 0; i < plan_.runs.size(); ++i)
    if (state_[i] != State::complete) t.push_back(i);
  return t;
}

void Session::announce(const std::string& how) const {
  int n_resume = 0;
  for (State s : state_) n_resume += s == State::resume;
  const int n_runs = int(plan_.runs.size());
  say(fmt::format("sweep: {} x {} = {} runs ({} complete, {} to resume, {} new); {}; output in {}/",
                  plural(int(plan_.points.size()), "point"), plural(int(plan_.seeds.size()), "seed"), n_runs,
                  n_complete_, n_resume, n_runs - n_complete_ - n_resume, how, plan_.out));
}

void Session::dry_run_listing() const {
  for (std::size_t i = 0; i < plan_.runs.size(); ++i) {
    const Run& r = plan_.runs[i];
    say(fmt::format("  {:<40} {:<8} {}", run_label(plan_, r), state_name(state_[i]),
                    state_[i] == State::complete
                        ? std::string("(skipped)")
                        : fmt::format("{}", fmt::join(child_args(o_, r, state_[i] == State::resume), " "))));
  }
  say("sweep: dry run: nothing started, nothing written");
}

void Session::lock() {
  fs::create_directories(plan_.out);
  const std::string lock = plan_.out + "/.sweep.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error(fmt::format("{}: another sheardem sweep is running in {}/ (or the lock cannot be "
                                         "taken: {}); wait for it to finish",
                                         lock, plan_.out, std::strerror(errno)));
}

void Session::started(std::size_t run, const std::string& where) {
  ++started_;
  if (!o_.quiet)
    say(fmt::format("sweep: start  {:<40} ({}){} [{}/{}]", run_label(plan_, plan_.runs[run]), state_name(state_[run]),
                    where.empty() ? "" : " " + where, started_, n_todo_));
}

void Session::try_ensemble(std::size_t point) {
  if (ensemble_tried_[point] || !point_complete(plan_, point)) return;
  ensemble_tried_[point] = true;
  try {
    if (write_point_ensemble(plan_, point)) {
      ++ensembles_;
      if (!o_.quiet)
        say(fmt::format("sweep: ensemble {} over {}", ensemble_path(plan_, point),
                        plural(int(plan_.seeds.size()), "seed")));
    }
  } catch (const std::exception& e) {
    ++ensemble_failures_;
    say(fmt::format("sweep: FAILED ensemble of {}: {}", plan_.points[point].name, e.what()));
  }
}

void Session::finished(std::size_t run, bool ok, double wall, const Where& w, const std::string& failure) {
  const Run& r = plan_.runs[run];
  ++done_;
  if (ok) {
    ++succeeded_;
    state_[run] = State::complete;
    write_where(r, w);
    if (!o_.quiet) say(fmt::format("sweep: done   {:<40} in {:.1f} s [{}/{}]", run_label(plan_, r), wall, done_, n_todo_));
  } else {
    ++failed_;
    say(fmt::format("sweep: FAILED {:<40} after {:.1f} s: {}; see {}/run.log\n{}", run_label(plan_, r), wall, failure,
                    r.dir, log_tail(r.dir + "/run.log", 3)));
  }
  try_ensemble(r.point);
  write_index(plan_);
}

void Session::abandoned(std::size_t run, const std::string& why) {
  ++failed_;
  say(fmt::format("sweep: FAILED {:<40} {}", run_label(plan_, plan_.runs[run]), why));
}

int Session::finish() {
  for (std::size_t p = 0; p < plan_.points.size(); ++p) try_ensemble(p);  // points complete from before
  write_index(plan_);
  const double wall = std::chrono::duration<double>(Clock::now().time_since_epoch()).count() - t0_;
  say(fmt::format("sweep: finished in {:.1f} s: {} done, {} failed, {} already complete, {} written{}; index "
                  "{}/sweep.h5",
                  wall, plural(succeeded_, "run"), failed_, n_complete_, plural(ensembles_, "ensemble"),
                  ensemble_failures_ > 0 ? fmt::format(", {} failed", plural(ensemble_failures_, "ensemble")) : "",
                  plan_.out));
  return failed_ + ensemble_failures_ > 0 ? 1 : 0;
}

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
