// The in-situ spectrum survives a kill and --restart: a resumed run ends with the spectrum.h5 of
// the unbroken run, every dataset and attribute bit for bit on Serial (within 1e-12 relative on
// OpenMP, whose NUFFT spreading adds with atomics, so two unbroken runs differ there too; see
// expect_same_spectrum).
//
// Two ways to kill, both with the same deck for every part of the run:
//  - in process, RunOptions::abandon_after_step: the run returns after that step as a kill -9
//    between two steps leaves the folder (no final outputs, no run.complete); deterministic, so
//    the kill lands mid-interval, after samples the checkpoint does not hold;
//  - the real thing: `sheardem run` as a child process, SIGKILL as soon as its first checkpoint
//    appears, then `sheardem run --restart`.
// Plus: a restart whose [spectrum] differs from the checkpoint's is refused naming the key, and a
// version 1 checkpoint (no spectrum state) resumes with a warning on stderr, never silently.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "deck/deck.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "stages/run.hpp"
#include "support/fixtures.hpp"
#include "support/h5_compare.hpp"

namespace {
namespace fs = std::filesystem;
using namespace sheardem;

const bool kSerial = std::string(SHEARDEM_TEST_BACKEND) == "Serial";
const double kTol = kSerial ? 0.0 : 1e-12;

// N = 256, 1200 steps (strain 0.06); a sample every 30 steps from strain 0 (after steps 30, 60,
// ..., 1200: 40 samples, 5 per checkpoint interval of 150 steps).
std::string deck_text(const std::string& spectrum_extra = "", int steps = 1200) {
  return std::string("[system]\nn_particles = 256\nphi = 0.84\nrelax_steps = 1000\n[shear]\nrate = 2.5e-3\n") +
         "[run]\ndt = 0.02\nreorder_every = 3\nsteps = " + std::to_string(steps) +
         "\nprogress_seconds = 0\nbackend = \"" + (kSerial ? "serial" : "openmp") +
         "\"\n[output]\ntimeseries_every = 50\ncheckpoint_every = 150\n"
         "[spectrum]\nenabled = true\ngrid = 16\nstrain_min = 0.0\nstrain_max = 1.0\nevery = 30\n" +
         spectrum_extra;
}

int run(const std::string& dir, bool restart, std::int64_t abandon = -1, const std::string& extra = "") {
  const Params p = parse_deck(deck_text(extra), "<restart spectrum test>");
  RunOptions o;
  o.out_dir = dir;
  o.restart = restart;
  o.quiet = true;
  o.abandon_after_step = abandon;
  return run_simulation(p, resolved_toml(p), o);
}

// A quiet restart into dir.
RunOptions quiet_restart(const std::string& dir) {
  RunOptions o;
  o.out_dir = dir;
  o.restart = true;
  o.quiet = true;
  return o;
}

std::int64_t n_samples(const std::string& file) {
  return io::H5File::open_read(file).read_attr<std::int64_t>("/", "n_samples");
}

std::string base_dir(const char* what) {
  // per process: two suites running at once (worktrees, CI clones) must not share it
  const std::string b = ::testing::TempDir() + "/sheardem_restart_spectrum_" + what + "_" + SHEARDEM_TEST_BACKEND + "_" +
                        std::to_string(::getpid());
  fs::remove_all(b);
  return b;
}

// The unbroken run, made once per test binary.
const std::string& whole_run() {
  static const std::string dir = [] {
    const std::string d = base_dir("whole") + "/whole";
    EXPECT_EQ(run(d, false), 0);
    return d;
  }();
  return dir;
}

// On OpenMP every value within 1e-12 of its dataset's largest, but the fast path's measured error
// (|F_fast - F_direct| / |F|, ~1e-8: a difference of two sums, so the atomics' reordering moves
// it by ~1e-16 / 1e-8 relative) within 1e-6, and the anisotropy fit and its jackknife within 1e-6:
// the Gauss-Newton fit (src/spectrum/anisotropy.cpp) stops where no step lowers the residual and
// accepts that point when the last step was under 1e-6, so the reordering's ~1e-16 can move the
// iteration it stops at and the result by up to that step (seen on a loaded 2-core machine:
// 4.7e-12, and on 2026-12-15 2.3e-8 relative on index_j3_h14 and 2e-7 on systematic; on
// 2026-12-22 1.6e-11 absolute, 3.3e-6 relative, on a systematic of 4.7e-6 and 4.4e-15 on a
// jackknife se of 2.4e-13). The fit is pinned to its step in units of A, so the anisotropy's
// values compare on the scale 1 (1e-6 absolute), not relative to values that are ~0. Serial is
// compared bitwise.
void expect_same_spectrum(const std::string& a, const std::string& b) {
  const test::H5Comparison c =
      kSerial ? test::compare_h5(a + "/spectrum.h5", b + "/spectrum.h5")
              : test::compare_h5(a + "/spectrum.h5", b + "/spectrum.h5", kTol,
                                 {{"/samples/error_estimate", 1e-6}, {"/@error_estimate", 1e-6},
                                  {"/anisotropy/", 1e-6}, {"/anisotropy_index", 1e-6},
                                  {"/anisotropy_index_se", 1e-6}, {"/errors/", 1e-6}},
                                 {{"/anisotropy/", 1.0}, {"/anisotropy_index", 1.0}, {"/anisotropy_index_se", 1.0}});
  EXPECT_TRUE(c.equal()) << c.report();
  EXPECT_GT(c.datasets, 30);
  EXPECT_GT(c.values, 40u * 256u);  // the block maps at least
}

TEST(RestartSpectrum, AbandonedMidIntervalThenRestartedEqualsUnbrokenRun) {
  const std::string whole = whole_run();
  ASSERT_EQ(n_samples(whole + "/spectrum.h5"), 40);
  const std::string dir = base_dir("abandon") + "/split";
  // last checkpoint at 600 (20 samples); samples 630, 660, 690 are taken and lost
  ASSERT_EQ(run(dir, false, 700), 137);
  ASSERT_FALSE(fs::exists(dir + "/run.complete"));
  const io::Checkpoint c = io::read_checkpoint(dir + "/checkpoint.h5");
  ASSERT_EQ(c.step, 600);
  ASSERT_FALSE(c.spectrum.empty());
  EXPECT_EQ(n_samples(dir + "/spectrum.h5"), 20);  // the file on disk is the checkpoint's: one interval lost at most
  ASSERT_EQ(run(dir, true), 0);
  EXPECT_EQ(n_samples(dir + "/spectrum.h5"), 40);
  expect_same_spectrum(whole, dir);
}

// Abandoned right after a checkpoint (nothing to redo) and twice in a row: the same file.
TEST(RestartSpectrum, RestartedTwiceEqualsUnbrokenRun) {
  const std::string dir = base_dir("twice") + "/split";
  ASSERT_EQ(run(dir, false, 300), 137);
  ASSERT_EQ(run(dir, true, 1000), 137);
  EXPECT_EQ(io::read_checkpoint(dir + "/checkpoint.h5").step, 900);
  ASSERT_EQ(run(dir, true), 0);
  expect_same_spectrum(whole_run(), dir);
}

// The sheardem executable next to the test binaries (as test_sweep_run finds it).
std::string sheardem_exe() {
  if (const char* e = std::getenv("SHEARDEM_EXE")) return e;
  return (fs::canonical("/proc/self/exe").parent_path().parent_path() / "bin" / "sheardem").string();
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Serial only: what it adds to the in-process tests (a real process killed, files as the kernel
// leaves them) does not depend on the backend, and the OpenMP child crawls under ctest's load.
TEST(RestartSpectrum, KilledWithSigkillThenRestartedEqualsUnbrokenRun) {
  if (!kSerial) GTEST_SKIP() << "Serial only (see above)";
  const std::string exe = sheardem_exe();
  ASSERT_TRUE(fs::exists(exe)) << exe << " missing: build the sheardem target";
  const std::string base = base_dir("sigkill");
  fs::create_directories(base);
  // Long enough (6000 steps, 200 samples: the block maps merge) that the kill lands long before the end.
  const std::string deck = base + "/deck.toml";
  std::ofstream(deck) << deck_text("", 6000);
  const std::string whole = base + "/whole", split = base + "/split";
  const std::vector<std::string> common = {exe, "run", deck, "--quiet", "--out"};
  auto args = [&](const std::string& out, bool restart) {
    std::vector<std::string> a = common;
    a.push_back(out);
    if (restart) a.push_back("--restart");
    return a;
  };
  const int w = wait_status(spawn(args(whole, false), base + "/whole.log"));
  ASSERT_TRUE(WIFEXITED(w) && WEXITSTATUS(w) == 0) << slurp(base + "/whole.log");

  const pid_t pid = spawn(args(split, false), base + "/split.log");
  const auto start = std::chrono::steady_clock::now();
  auto checkpoint_step = [&]() -> std::int64_t {
    try {
      return io::read_checkpoint_file(split + "/checkpoint.h5").step;
    } catch (const std::exception&) {
      return -1;  // not there yet, or replaced while we read
    }
  };
  // after the third checkpoint (spectrum samples in it), somewhere in the next interval or two
  while (checkpoint_step() < 450 && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const int k = wait_status(pid);
  ASSERT_TRUE(WIFSIGNALED(k) && WTERMSIG(k) == SIGKILL)
      << "the run ended before the kill: " << slurp(base + "/split.log");
  ASSERT_FALSE(fs::exists(split + "/run.complete"));
  const io::Checkpoint c = io::read_checkpoint(split + "/checkpoint.h5");
  ASSERT_LT(c.step, 6000);
  // at most one interval lost: spectrum.h5 on disk has the checkpoint's samples (one interval more
  // if the kill fell between writing spectrum.h5 and checkpoint.h5: the spectrum is written first,
  // stages/run.cpp write_checkpoint, and the restart rewrites it from the checkpoint)
  const std::int64_t at_kill = fs::exists(split + "/spectrum.h5") ? n_samples(split + "/spectrum.h5") : 0;
  const std::int64_t in_checkpoint = c.step / 30;
  EXPECT_TRUE(at_kill == in_checkpoint || at_kill == in_checkpoint + 5) << at_kill << " vs " << in_checkpoint;
  const int r = wait_status(spawn(args(split, true), base + "/restart.log"));
  ASSERT_TRUE(WIFEXITED(r) && WEXITSTATUS(r) == 0) << slurp(base + "/restart.log");
  EXPECT_NE(slurp(base + "/restart.log").find(fmt::format("in-situ spectrum at {} samples", in_checkpoint)),
            std::string::npos)
      << slurp(base + "/restart.log");
  EXPECT_EQ(n_samples(split + "/spectrum.h5"), 200);
  std::printf("killed at checkpoint step %lld (%lld samples on disk), resumed to 200 samples\n",
              (long long)c.step, (long long)at_kill);
  expect_same_spectrum(whole, split);
}

// A restart whose [spectrum] differs from the checkpoint's is refused, naming the key, and leaves
// the folder as it was.
TEST(RestartSpectrum, DifferentSpectrumSettingsAreRefused) {
  const std::string dir = base_dir("refuse") + "/run";
  ASSERT_EQ(run(dir, false, 160), 137);
  const std::string resolved = slurp(dir + "/deck.resolved.toml");
  const struct {
    const char* toml;  // replaces the key's line in [spectrum] (or is added)
    const char* key;
  } cases[] = {{"grid = 12", "spectrum.grid"},
               {"every = 60", "spectrum.every"},
               {"strain_max = 0.5", "spectrum.strain_max"},
               {"method = \"exact\"", "spectrum.method"}};
  for (const auto& cs : cases) {
    std::string text = deck_text();
    const std::string key = std::string(cs.key).substr(9);
    // replace the key's line, or add it
    const auto at = text.find("\n" + key + " = ");
    if (at != std::string::npos) text.erase(at + 1, text.find('\n', at + 1) - at);
    text += std::string(cs.toml) + "\n";
    const Params p = parse_deck(text, "<refusal>");
    try {
      run_simulation(p, resolved_toml(p), quiet_restart(dir));
      ADD_FAILURE() << cs.key << ": the restart was not refused";
    } catch (const DeckError& e) {
      EXPECT_EQ(e.key(), cs.key);
      EXPECT_NE(std::string(e.what()).find(cs.key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot mix samples"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << cs.key << ": refused, but not as a DeckError naming the key: " << e.what();
    }
  }
  {  // spectrum disabled in the deck
    Params p = parse_deck(deck_text(), "<refusal>");
    p.spectrum.enabled = false;
    try {
      run_simulation(p, resolved_toml(p), quiet_restart(dir));
      ADD_FAILURE() << "spectrum.enabled: the restart was not refused";
    } catch (const DeckError& e) {
      EXPECT_EQ(e.key(), "spectrum.enabled");
    }
  }
  EXPECT_EQ(slurp(dir + "/deck.resolved.toml"), resolved);
  ASSERT_EQ(run(dir, true), 0);  // the same deck still resumes
}

// A version 1 checkpoint (written before /spectrum existed) resumes with the spectrum from the
// restart on, and says so on stderr.
TEST(RestartSpectrum, VersionOneCheckpointRestartsTheSpectrumWithAWarning) {
  const std::string dir = base_dir("v1") + "/run";
  ASSERT_EQ(run(dir, false, 600), 137);
  for (const std::string& f : {dir + "/checkpoint.h5", dir + "/checkpoint.h5.prev"}) {
    const hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(h, 0) << f;
    ASSERT_GE(H5Ldelete(h, "/spectrum", H5P_DEFAULT), 0);
    const hid_t a = H5Aopen(h, "format_version", H5P_DEFAULT);
    const std::int64_t one = 1;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT64, &one), 0);
    H5Aclose(a);
    H5Fclose(h);
  }
  const io::Checkpoint c = io::read_checkpoint(dir + "/checkpoint.h5");
  ASSERT_EQ(c.format_version, 1);
  ASSERT_TRUE(c.spectrum.empty());
  ::testing::internal::CaptureStderr();
  const int rc = run(dir, true);
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(rc, 0);
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  EXPECT_NE(err.find("version 1 checkpoint"), std::string::npos) << err;
  EXPECT_NE(err.find("the spectrum restarts at step 600"), std::string::npos) << err;
  EXPECT_EQ(n_samples(dir + "/spectrum.h5"), 20);  // steps 630 .. 1200
}

}  // namespace
