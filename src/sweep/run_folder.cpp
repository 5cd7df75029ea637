// One run's folder: its deck file, run.log header, lock, run.where, and a start in this process.
#include "sweep/run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sched.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/atomic_write.hpp"
#include "sweep/session.hpp"

namespace sheardem::sweep {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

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

std::string run_deck_path(const Run& r) { return r.dir + "/sweep_point.toml"; }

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

std::vector<std::string> child_args(const Options& o, const Run& r, bool restart) {
  std::vector<std::string> args = {o.executable, "run", run_deck_path(r), "--out", r.dir, "--quiet"};
  if (restart) args.emplace_back("--restart");
  return args;
}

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

std::string plural(int n, const char* word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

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

}  // namespace sheardem::sweep
