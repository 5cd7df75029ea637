// Sweeps past one machine (docs/scale-out.md), end to end with the real executable:
//   - `mpirun -np 3 sheardem sweep`: every run complete, two worker ranks used (/runs/rank), the
//     ensembles bitwise equal to the local sweep's;
//   - a worker killed midway (SIGKILL, sent by the test: KillRunHolder) under --enable-recovery: its
//     run is re-queued and resumed on the other rank, the ensembles still bitwise equal;
//   - the same kill without --enable-recovery: mpirun stops the job, rank 0 names the runs in
//     flight, and a second mpirun resumes and completes them (bitwise again);
//   - the Slurm workflow: --emit-slurm writes an array script whose tasks (run here by setting
//     SLURM_ARRAY_TASK_ID) and --collect give the same ensembles; --collect of an incomplete sweep
//     names the missing run; --run out of range is bad input.
// The MPI cases need a build with MPI (CI: SHEARDEM_REQUIRE_ALL) and skip otherwise.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/hdf5_file.hpp"
#include "sheardem/config.hpp"
#include "support/cli.hpp"
#include "support/h5_compare.hpp"

namespace fs = std::filesystem;
using sheardem::io::H5File;

namespace {

using sheardem::test::count;
using sheardem::test::quoted;
using sheardem::test::read_text;
using sheardem::test::Result;
using sheardem::test::sheardem_exe;

// A shell command line with OMP_PROC_BIND=false and, as root, Open MPI's consent to run as root.
Result shell(const fs::path& dir, const std::string& cmd) {
  return sheardem::test::shell(dir, "OMP_PROC_BIND=false OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + cmd);
}

// The example sweep of the issue: inputs/sweep_example.toml, N = 256 at phi 0.80 and 0.84 x seeds
// 1, 2, to strain 0.2 (about a second per run).
const std::string kDeck = read_text(std::string(SHEARDEM_SOURCE_DIR) + "/inputs/sweep_example.toml");

const std::vector<std::string> kPoints = {"phi=0.8", "phi=0.84"};

class SweepScaleOut : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(sheardem_exe())) << sheardem_exe() << " missing: build the sheardem target";
    dir_ = fs::temp_directory_path() / ("sheardem_test_sweep_mpi_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "sweep.toml") << kDeck;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string sweep(const fs::path& out, const std::string& more = "") const {
    return quoted(sheardem_exe()) + " sweep " + quoted((dir_ / "sweep.toml").string()) + " --out " +
           quoted(out.string()) + " --threads-per-run 1 " + more;
  }
  static std::string mpirun(const std::string& flags) {
#ifdef SHEARDEM_ENABLE_MPI
    return std::string("timeout 300 '") + SHEARDEM_MPIEXEC + "' --oversubscribe " + flags + " -np 3 ";
#else
    return flags;
#endif
  }
  // The local sweep everything is compared with (once per test: seconds).
  fs::path reference() {
    const fs::path ref = dir_ / "local";
    const Result r = shell(dir_, sweep(ref, "--jobs 2"));
    EXPECT_EQ(r.status, 0) << r.output;
    return ref;
  }
  void expect_same_ensembles(const fs::path& a, const fs::path& b) const {
    for (const auto& p : kPoints) {
      ASSERT_TRUE(fs::exists(b / p / "spectrum.h5")) << b / p;
      const auto cmp = sheardem::test::compare_h5((a / p / "spectrum.h5").string(), (b / p / "spectrum.h5").string());
      // every dataset and attribute bit for bit, but /@source: the runs' decks, which name their folders
      std::string report;
      for (const auto& d : cmp.differences)
        if (d.rfind("/@source:", 0) != 0) report += d + "\n";
      EXPECT_TRUE(report.empty()) << p << ":\n" << report;
      EXPECT_GT(cmp.values, 1000u);
    }
  }
  fs::path dir_;
};

// The fault, injected from outside as the machine would inject it: SIGKILL to the process that
// runs `run_dir` (the worker rank holding its <run_dir>/.run.lock open, sweep/run_folder.cpp),
// `delay` seconds after it is first seen there, once. The product has no hook for it: the binary
// under test is the one shipped.
class KillRunHolder {
 public:
  KillRunHolder(const fs::path& run_dir, double delay) : thread_([this, lock = run_dir / ".run.lock", delay] {
    while (!done_) {
      if (const pid_t pid = holder(lock); pid > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(delay));
        ::kill(pid, SIGKILL);
        killed_ = pid;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }) {}
  ~KillRunHolder() { stop(); }
  KillRunHolder(const KillRunHolder&) = delete;
  KillRunHolder& operator=(const KillRunHolder&) = delete;
  // Stops watching; the process killed (0: none held the lock while watched).
  pid_t stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
    return killed_;
  }

 private:
  // The process with `lock` open (its /proc/<pid>/fd), 0 when none.
  static pid_t holder(const fs::path& lock) {
    std::error_code ec;
    if (!fs::exists(lock, ec)) return 0;
    const fs::path target = fs::canonical(lock, ec);
    if (ec) return 0;
    for (const auto& proc : fs::directory_iterator("/proc", ec)) {
      const std::string name = proc.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::error_code fd_ec;
      for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
        std::error_code link_ec;
        if (fs::read_symlink(fd.path(), link_ec) == target) return pid_t(std::stol(name));
      }
    }
    return 0;
  }

  std::atomic<bool> done_{false};
  std::atomic<pid_t> killed_{0};
  std::thread thread_;  // last: it reads the members above
};

std::vector<std::int64_t> ranks_of(const fs::path& out) {
  const H5File f = H5File::open_read((out / "sweep.h5").string());
  return f.read_1d<std::int64_t>("/runs/rank", 4);
}

}  // namespace

TEST_F(SweepScaleOut, MpiSweepUsesTwoWorkersAndMatchesTheLocalSweepBitwise) {
#ifndef SHEARDEM_ENABLE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  const fs::path ref = reference(), out = dir_ / "mpi";
  const Result r = shell(dir_, mpirun("") + sweep(out));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("MPI: rank 0 schedules, 2 worker ranks run"), std::string::npos) << r.output;
  const H5File f = H5File::open_read((out / "sweep.h5").string());
  EXPECT_EQ(f.read_1d<std::int64_t>("/runs/complete", 4), (std::vector<std::int64_t>{1, 1, 1, 1}));
  const auto ranks = ranks_of(out);
  const std::set<std::int64_t> used(ranks.begin(), ranks.end());
  EXPECT_EQ(used, (std::set<std::int64_t>{1, 2})) << "both worker ranks must run something";
  for (const auto& how : f.read_strings("/runs/how")) EXPECT_EQ(how, "mpi");
  for (const auto& host : f.read_strings("/runs/host")) EXPECT_FALSE(host.empty());
  for (double w : f.read_1d<double>("/runs/wall_s", 4)) EXPECT_GT(w, 0.0);
  EXPECT_EQ(f.read_1d<std::int64_t>("/points/ensemble", 2), (std::vector<std::int64_t>{1, 1}));
  expect_same_ensembles(ref, out);

  // the local sweep's index says how its runs ran
  const H5File g = H5File::open_read((ref / "sweep.h5").string());
  for (const auto& how : g.read_strings("/runs/how")) EXPECT_EQ(how, "local");
  EXPECT_EQ(g.read_1d<std::int64_t>("/runs/rank", 4), (std::vector<std::int64_t>{-1, -1, -1, -1}));
}

TEST_F(SweepScaleOut, KilledWorkerHasItsRunRequeued) {
#ifndef SHEARDEM_ENABLE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  const fs::path ref = reference(), out = dir_ / "killed";
  // (0.15 s: well inside the run, which takes 0.5 - 1.1 s on 2 cores; at 0.4 s a fast run had
  // sometimes finished, and the kill then hit the rank's next run)
  KillRunHolder killer(out / "phi=0.8" / "seed1", 0.15);
  const Result r = shell(dir_, mpirun("--enable-recovery") + sweep(out, "--heartbeat 0.5"));
  ASSERT_GT(killer.stop(), 0) << "no worker was seen running phi=0.8/seed1\n" << r.output;
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("phi=0.8/seed1 goes back to the queue (try 2 of 3 next)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4 runs done, 0 failed"), std::string::npos) << r.output;
  const H5File f = H5File::open_read((out / "sweep.h5").string());
  EXPECT_EQ(f.read_1d<std::int64_t>("/runs/complete", 4), (std::vector<std::int64_t>{1, 1, 1, 1}));
  // two starts in the killed run's log: the killed one and the re-queued one
  const std::string log = read_text(out / "phi=0.8" / "seed1" / "run.log");
  EXPECT_EQ(count(log, "# sheardem sweep"), 2) << log;
  expect_same_ensembles(ref, out);
}

TEST_F(SweepScaleOut, WithoutRecoveryTheJobStopsNamingTheRunAndASecondMpirunResumes) {
#ifndef SHEARDEM_ENABLE_MPI
  GTEST_SKIP() << "built without MPI";
#endif
  const fs::path ref = reference(), out = dir_ / "stopped";
  KillRunHolder killer(out / "phi=0.8" / "seed1", 0.15);
  const Result r = shell(dir_, mpirun("") + sweep(out, "--heartbeat 0.5"));
  ASSERT_GT(killer.stop(), 0) << "no worker was seen running phi=0.8/seed1\n" << r.output;
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.status, 124) << "a hang: " << r.output;
  const auto flight = r.output.find("in flight:\n");
  ASSERT_NE(flight, std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  phi=0.8/seed1 on rank", flight), std::string::npos) << r.output;
  const Result again = shell(dir_, mpirun("") + sweep(out));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("0 failed"), std::string::npos) << again.output;
  expect_same_ensembles(ref, out);
}

TEST_F(SweepScaleOut, SlurmArrayTasksAndCollectMatchTheLocalSweep) {
  const fs::path ref = reference(), out = dir_ / "slurm", script = dir_ / "sweep.sbatch";
  Result r = shell(dir_, sweep(out, "--emit-slurm '" + script.string() + "' --slurm-option '--time=01:00:00'"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string text = read_text(script);
  EXPECT_NE(text.find("#SBATCH --array=0-3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("#SBATCH --time=01:00:00\n"), std::string::npos) << text;
  EXPECT_NE(text.find("#      1: phi=0.8/seed2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("--run \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << text;

  // before any task: --collect names what is missing and fails
  r = shell(dir_, sweep(out, "--collect"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("not complete: run 3 phi=0.84/seed2 (new)"), std::string::npos) << r.output;

  // the array's tasks, in an order Slurm might pick, one of them twice (the second does nothing)
  for (const char* task : {"3", "0", "2", "1", "3"}) {
    r = shell(dir_, std::string("SLURM_ARRAY_TASK_ID=") + task + " SLURM_CPUS_PER_TASK=1 bash '" + script.string() + "'");
    ASSERT_EQ(r.status, 0) << "task " << task << ":\n" << r.output;
  }
  EXPECT_NE(r.output.find("is complete: nothing to do"), std::string::npos) << r.output;
  r = shell(dir_, sweep(out, "--collect"));
  ASSERT_EQ(r.status, 0) << r.output;
  const H5File f = H5File::open_read((out / "sweep.h5").string());
  for (const auto& how : f.read_strings("/runs/how")) EXPECT_EQ(how, "task");
  EXPECT_EQ(f.read_1d<std::int64_t>("/points/ensemble", 2), (std::vector<std::int64_t>{1, 1}));
  expect_same_ensembles(ref, out);

  r = shell(dir_, sweep(out, "--run 4"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--run 4: out of range; allowed: 0 <= I <= 3"), std::string::npos) << r.output;
}
