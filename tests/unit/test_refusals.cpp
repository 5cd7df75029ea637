// Requests that cannot be right are refused up front with exit 2 and a message naming the key or
// option, the value and what is allowed (issue 26, causes 5 and 7 and the minor items): a
// directory or FIFO as the deck, a run beyond the memory limit, a spectrum grid beyond the deck's
// cap, an empty --out, an output directory that cannot be created, a seed past int64.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "support/cli.hpp"

namespace {
namespace fs = std::filesystem;
using sheardem::test::cli;

class Refusals : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sheardem_refusals_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    deck_ = (dir_ / "deck.toml").string();
    std::ofstream(deck_) << "[system]\nn_particles = 64\n[run]\ndt = 0.02\nsteps = 10\nprogress_seconds = 0\n"
                            "[output]\ndir = \"" << (dir_ / "out").string() << "\"\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string deck_;
};

TEST_F(Refusals, ADirectoryOrAFifoIsNoDeck) {
  for (const char* cmd : {"run", "check"}) {
    const auto r = cli(dir_, std::string(cmd) + " " + dir_.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("is a directory, not a deck file"), std::string::npos) << r.output;
  }
  const std::string fifo = (dir_ / "deck.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = cli(dir_, "check " + fifo);  // must not block waiting for a writer
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("is a FIFO"), std::string::npos) << r.output;
  // and as an HDF5 input
  const auto s = cli(dir_, "spectrum " + fifo + " --out " + (dir_ / "e.h5").string());
  EXPECT_EQ(s.status, 2) << s.output;
}

TEST_F(Refusals, ARunBeyondTheMemoryLimitIsRefusedBeforeAllocating) {
  auto r = cli(dir_, "run " + deck_ + " --set system.n_particles=1000000 --max-memory 0.5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("system.n_particles = 1000000: the run needs about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--max-memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "refused before anything was written";
  // the documented maximum, 1e8 disks, against this machine's memory (> 120 GiB needed)
  r = cli(dir_, "check " + deck_ + " --set system.n_particles=100000000 --max-memory 64");
  EXPECT_EQ(r.status, 2) << r.output;
  // check prints the estimate
  r = cli(dir_, "check " + deck_);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("# memory estimate of this run: about"), std::string::npos) << r.output;
}

TEST_F(Refusals, TheCommandLineGetsTheDecksGridCap) {
  const auto r = cli(dir_, "spectrum nothing.h5 --grid 100000");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--grid 100000: allowed an even integer in [4, 4096]"), std::string::npos) << r.output;
}

TEST_F(Refusals, AnEmptyOutOrAnOutputDirThatCannotBeMadeNamesTheKey) {
  auto r = cli(dir_, "run " + deck_ + " --out ''");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--out '': an empty output directory"), std::string::npos) << r.output;
  std::ofstream(dir_ / "a_file") << "x";  // a directory under a regular file cannot be created (even by root)
  r = cli(dir_, "run " + deck_ + " --set output.dir=" + (dir_ / "a_file" / "sub").string() + " --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("output.dir = \""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot write there"), std::string::npos) << r.output;
}

TEST_F(Refusals, ASeedPastInt64SaysTheLimitItBroke) {
  const auto r = cli(dir_, "check " + deck_ + " --set system.seed=18446744073709551615");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("at most 9223372036854775807"), std::string::npos) << r.output;
}

}  // namespace
