// The bookkeeping of a sweep (session.hpp): the state of its runs, the point ensembles, the index
// sweep.h5 and the Session every scheduler reports to.
#include "sweep/session.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "deck/compare.hpp"
#include "deck/deck.hpp"
#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
#include "sweep/ensemble.hpp"
#include "sweep/run_folder.hpp"

namespace sheardem::sweep {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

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
      // by its inputs: the derived tables are the checks of the sheardem that wrote it
      Params q = parse_deck(deck::without_derived_tables(read_file(resolved), resolved), resolved);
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

}  // namespace sheardem::sweep
