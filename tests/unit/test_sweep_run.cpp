// `sheardem sweep` end to end with the real executable: a 2 points x 2 seeds sweep of N = 64
// disks (a few hundred steps each), its layout, ensembles and index; a rerun that skips
// everything; a rerun after deleting one run.complete that redoes only that run; a failing run
// (exit 1 after the others finished); a bad point (exit 2, nothing started); `sheardem run` of a
// sweep deck (exit 2, pointing to `sheardem sweep`).
#include <gtest/gtest.h>
#include <Kokkos_Macros.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;
using sheardem::io::H5File;

namespace {

using sheardem::test::cli;
using sheardem::test::count;
using sheardem::test::read_text;
using sheardem::test::Result;
using sheardem::test::sheardem_exe;

// N = 64 to 300 steps, spectrum sampled every 50 steps, checkpoints every 100. On the Serial
// backend where there is one: two runs at once must not oversubscribe OpenMP threads under ctest -j.
#ifdef KOKKOS_ENABLE_SERIAL
#define SWEEP_TEST_BACKEND "serial"
#else
#define SWEEP_TEST_BACKEND "default"
#endif
const std::string kDeck = R"([system]
n_particles = 64
phi = 0.8
relax_steps = 2000
[shear]
rate = 2.5e-3
[run]
steps = 300
progress_seconds = 0
backend = ")" SWEEP_TEST_BACKEND R"("
[output]
dir = "unused"
checkpoint_every = 100
[spectrum]
enabled = true
grid = 8
strain_min = 0.0
every = 50
[sweep]
"system.phi" = [0.8, 0.82]
seeds = [1, 2]
jobs = 2
)";

class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(sheardem_exe())) << sheardem_exe() << " missing: build the sheardem target";
    dir_ = fs::temp_directory_path() / ("sheardem_test_sweep_run_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write_deck(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(SweepRun, RunsSkipsAndRedoesOnlyTheIncompleteRun) {
  const fs::path deck = write_deck("sweep.toml", kDeck), out = dir_ / "out";
  const std::string args = "sweep '" + deck.string() + "' --out '" + out.string() + "'";
  Result r = cli(dir_, args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 points x 2 seeds = 4 runs (0 complete, 0 to resume, 4 new); 2 at a time"), std::string::npos)
      << r.output;
  EXPECT_EQ(count(r.output, "sweep: start "), 4) << r.output;
  EXPECT_EQ(count(r.output, "sweep: done "), 4) << r.output;

  const std::vector<std::string> points = {"phi=0.8", "phi=0.82"};
  for (const auto& p : points) {
    for (const char* seed : {"seed1", "seed2"}) {
      const fs::path run = out / p / seed;
      for (const char* f : {"run.complete", "run.log", "timeseries.h5", "checkpoint.h5", "spectrum.h5",
                            "deck.resolved.toml", "sweep_point.toml"})
        EXPECT_TRUE(fs::exists(run / f)) << run / f;
      EXPECT_EQ(read_text(run / "deck.resolved.toml").find("[sweep]"), std::string::npos);
      EXPECT_NE(read_text(run / "deck.resolved.toml").find(std::string("seed = ") + (seed + 4)), std::string::npos);
    }
    // The ensemble: the mean of the two seeds' maps, SE = max(|difference| / 2, own SEs propagated).
    const H5File e = H5File::open_read((out / p / "spectrum.h5").string());
    const H5File a = H5File::open_read((out / p / "seed1" / "spectrum.h5").string());
    const H5File b = H5File::open_read((out / p / "seed2" / "spectrum.h5").string());
    EXPECT_EQ(e.read_string_attr("/", "format"), "sheardem-spectrum");
    EXPECT_EQ(e.read_attr<std::int64_t>("/", "n_seeds"), 2);
    EXPECT_EQ(e.read_string_attr("/", "seeds"), "1,2");
    // every spectrum reader reads it: the groups' attributes too (the plot tool needs /anisotropy's)
    for (const char* attr : {"method", "knot_spacing", "converged"})
      EXPECT_TRUE(e.has_attr("/anisotropy", attr)) << attr;
    EXPECT_EQ(e.read_string_attr("/anisotropy", "method"), a.read_string_attr("/anisotropy", "method"));
    const auto E = e.read_2d<double>("/shells/harmonic_cos", 3, 9), A = a.read_2d<double>("/shells/harmonic_cos", 3, 9),
               B = b.read_2d<double>("/shells/harmonic_cos", 3, 9);
    const auto se = e.read_2d<double>("/shells/harmonic_cos_se", 3, 9),
               sa = a.read_2d<double>("/shells/harmonic_cos_se", 3, 9),
               sb = b.read_2d<double>("/shells/harmonic_cos_se", 3, 9);
    for (std::size_t i = 0; i < E.size(); ++i) {
      EXPECT_NEAR(E[i], 0.5 * (A[i] + B[i]), 1e-12 * std::abs(A[i] + B[i]));
      // the larger of the seed scatter and the runs' own errors propagated to the mean
      const double expect = std::max(0.5 * std::abs(A[i] - B[i]), 0.5 * std::sqrt(sa[i] * sa[i] + sb[i] * sb[i]));
      EXPECT_NEAR(se[i], expect, 1e-9 * std::abs(A[i] + B[i]) + 1e-12 * expect);
    }
  }
  {
    const H5File s = H5File::open_read((out / "sweep.h5").string());
    EXPECT_EQ(s.read_string_attr("/", "format"), "sheardem-sweep");
    EXPECT_EQ(s.read_attr<std::int64_t>("/", "format_version"), 2);
    EXPECT_EQ(s.read_string_attr("/", "parameters"), "system.phi");
    EXPECT_EQ(s.read_string_attr("/", "point_dirs"), "phi=0.8,phi=0.82");
    EXPECT_EQ(s.read_string_attr("/", "seeds"), "1,2");
    EXPECT_EQ(s.read_string_attr("/", "deck"), kDeck);
    EXPECT_EQ(s.read_2d<double>("/points/values", 2, 1), (std::vector<double>{0.8, 0.82}));
    EXPECT_EQ(s.read_1d<std::int64_t>("/points/complete_seeds"), (std::vector<std::int64_t>{2, 2}));
    EXPECT_EQ(s.read_1d<std::int64_t>("/points/ensemble"), (std::vector<std::int64_t>{1, 1}));
  }

  // Everything complete: nothing starts.
  r = cli(dir_, args + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(4 complete, 0 to resume, 0 new)"), std::string::npos) << r.output;
  EXPECT_EQ(count(r.output, "sweep: start "), 0) << r.output;

  // One run.complete gone: only that run is redone (resumed from its checkpoint).
  fs::remove(out / "phi=0.82" / "seed2" / "run.complete");
  {
    const H5File s = H5File::open_read((out / "sweep.h5").string());
    EXPECT_EQ(s.read_1d<std::int64_t>("/points/complete_seeds"), (std::vector<std::int64_t>{2, 2}));  // not rewritten yet
  }
  r = cli(dir_, args + " --dry-run");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(3 complete, 1 to resume, 0 new)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--restart"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "phi=0.82" / "seed2" / "run.complete"));  // a dry run writes nothing
  r = cli(dir_, args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(count(r.output, "sweep: start "), 1) << r.output;
  EXPECT_NE(r.output.find("sweep: start  phi=0.82/seed2"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "phi=0.82" / "seed2" / "run.complete"));
  for (const auto& p : points)
    for (const char* seed : {"seed1", "seed2"}) {
      const std::string log = read_text(out / p / seed / "run.log");
      const bool redone = p == "phi=0.82" && std::string(seed) == "seed2";
      EXPECT_EQ(count(log, "# sheardem sweep "), redone ? 2 : 1) << p << "/" << seed << ":\n" << log;
      EXPECT_NE(log.find("OMP_NUM_THREADS="), std::string::npos) << log;
      if (redone) {
        EXPECT_NE(log.find("restart: step 300"), std::string::npos) << log;
      }
    }
}

TEST_F(SweepRun, BadPointStartsNothingAndRunRefusesSweepDecks) {
  std::string text = kDeck;
  text.replace(text.find("[0.8, 0.82]"), 11, "[0.8, 0.97]");
  const fs::path deck = write_deck("bad.toml", text), out = dir_ / "out";
  Result r = cli(dir_, "sweep '" + deck.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("phi = 0.97: out of range; allowed: 0 < phi < 0.95"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));

  r = cli(dir_, "run '" + write_deck("good.toml", kDeck).string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sheardem sweep"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = cli(dir_, "check '" + (dir_ / "good.toml").string() + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("[sweep]"), std::string::npos) << r.output;
}

#ifndef KOKKOS_ENABLE_CUDA
TEST_F(SweepRun, FailedRunGivesExitOneAfterTheOthers) {
  // run.backend = "cuda" passes the deck but this build has no CUDA: that run exits 1.
  std::string text = kDeck;
  text.replace(text.find("\"system.phi\" = [0.8, 0.82]"), 26, "\"run.backend\" = [\"cuda\", \"serial\"]");
  text.replace(text.find("seeds = [1, 2]"), 14, "seeds = [3]");
  const fs::path deck = write_deck("fail.toml", text), out = dir_ / "out";
  const Result r = cli(dir_, "sweep '" + deck.string() + "' --out '" + out.string() + "' --jobs 1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED backend=cuda/seed3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exit status 1"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "backend=serial" / "seed3" / "run.complete"));
  EXPECT_TRUE(fs::exists(out / "backend=serial" / "spectrum.h5"));
  EXPECT_FALSE(fs::exists(out / "backend=cuda" / "spectrum.h5"));
  const H5File s = H5File::open_read((out / "sweep.h5").string());
  EXPECT_EQ(s.read_1d<std::int64_t>("/points/complete_seeds"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(s.read_1d<std::int64_t>("/points/ensemble"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_TRUE(std::isnan(s.read_2d<double>("/points/values", 2, 1)[0]));
}
#endif
