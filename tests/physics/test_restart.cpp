// A run split in two by a checkpoint and --restart follows the unbroken run bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "io/checkpoint.hpp"
#include "stages/run.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;

std::string deck_text(int steps) {
  return std::string("[system]\nn_particles = 256\nphi = 0.84\nrelax_steps = 1000\n[shear]\nrate = 2.5e-3\n") +
         "[run]\ndt = 0.02\nreorder_every = 3\nsteps = " + std::to_string(steps) + "\nprogress_seconds = 0\nbackend = \"" +
         (std::string(SHEARDEM_TEST_BACKEND) == "OpenMP" ? "openmp" : "serial") +
         "\"\n[output]\ntimeseries_every = 50\ncheckpoint_every = 300\n";
}

io::Checkpoint run(const std::string& dir, int steps, bool restart) {
  const Params p = parse_deck(deck_text(steps), "<restart test>");
  RunOptions o;
  o.out_dir = dir;
  o.restart = restart;
  o.quiet = true;
  EXPECT_EQ(run_simulation(p, resolved_toml(p), o), 0);
  return io::read_checkpoint(dir + "/checkpoint.h5");
}

TEST(Restart, SplitRunEqualsUnbrokenRun) {
  // per process: two suites running at once (worktrees, CI clones) must not share it
  const std::string base =
      ::testing::TempDir() + "/sheardem_restart_" + SHEARDEM_TEST_BACKEND + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(base);
  const io::Checkpoint whole = run(base + "/whole", 900, false);
  run(base + "/split", 600, false);
  const io::Checkpoint split = run(base + "/split", 900, true);
  ASSERT_EQ(whole.step, 900);
  ASSERT_EQ(split.step, 900);
  EXPECT_EQ(whole.id, split.id);
  // bitwise: vector<double> == compares every value exactly
  EXPECT_EQ(whole.x, split.x);
  EXPECT_EQ(whole.y, split.y);
  EXPECT_EQ(whole.vx, split.vx);
  EXPECT_EQ(whole.vy, split.vy);
  EXPECT_EQ(whole.omega, split.omega);
  EXPECT_EQ(whole.spring_x, split.spring_x);
  EXPECT_EQ(whole.le_offset, split.le_offset);
  EXPECT_GT(whole.contacts(), 100u);
  EXPECT_EQ(whole.scalars.at("shear_work"), split.scalars.at("shear_work"));
}
}  // namespace
