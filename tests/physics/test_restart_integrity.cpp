// A restart continues the same run or refuses (issue 26): another physics is refused naming the
// key and both values; a checkpoint past the deck's end is refused; a kill at the worst moment
// (after the time series is written, before the checkpoint is) leaves no hole: the restarted
// run's timeseries.h5 equals the unbroken run's bit for bit, and snapshots.xmf lists every snapshot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "deck/deck.hpp"
#include "io/timeseries.hpp"
#include "stages/run.hpp"
#include "support/cli.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
namespace fs = std::filesystem;

std::string deck_text(int steps, const std::string& extra = "") {
  return std::string("[system]\nn_particles = 256\nphi = 0.84\nrelax_steps = 1000\n[shear]\nrate = 2.5e-3\n") +
         "[run]\ndt = 0.02\nsteps = " + std::to_string(steps) + "\nprogress_seconds = 0\nbackend = \"" +
         (std::string(SHEARDEM_TEST_BACKEND) == "OpenMP" ? "openmp" : "serial") +
         "\"\n[output]\ntimeseries_every = 50\ncheckpoint_every = 300\nsnapshot_every = 250\n" + extra;
}

int run(const std::string& dir, const std::string& deck, bool restart, std::int64_t abandon_mid = -1) {
  const Params p = parse_deck(deck, "<restart integrity test>");
  RunOptions o;
  o.out_dir = dir;
  o.restart = restart;
  o.quiet = true;
  o.abandon_mid_checkpoint_at_step = abandon_mid;
  testing::internal::CaptureStdout();
  try {
    const int rc = run_simulation(p, resolved_toml(p), o);
    testing::internal::GetCapturedStdout();
    return rc;
  } catch (...) {
    testing::internal::GetCapturedStdout();
    throw;
  }
}

std::string base_dir(const char* name) {
  const std::string b = ::testing::TempDir() + "/sheardem_" + name + "_" + SHEARDEM_TEST_BACKEND + "_" +
                        std::to_string(::getpid());
  fs::remove_all(b);
  return b;
}

::testing::AssertionResult same_series(const io::TimeSeries& a, const io::TimeSeries& b) {
  if (a.names != b.names) return ::testing::AssertionFailure() << "columns differ";
  if (a.rows() != b.rows()) return ::testing::AssertionFailure() << a.rows() << " rows vs " << b.rows();
  for (std::size_t k = 0; k < a.names.size(); ++k)
    for (std::size_t r = 0; r < a.rows(); ++r)
      if (std::memcmp(&a.columns[k][r], &b.columns[k][r], sizeof(double)) != 0)
        return ::testing::AssertionFailure() << a.names[k] << "[" << r << "]: " << a.columns[k][r] << " vs "
                                             << b.columns[k][r];
  return ::testing::AssertionSuccess();
}

TEST(RestartIntegrity, AKillBetweenTheTimeSeriesAndTheCheckpointLeavesNoHole) {
  const std::string base = base_dir("no_hole");
  ASSERT_EQ(run(base + "/whole", deck_text(900), false), 0);
  // killed at step 600: the time series holds rows to 600, the checkpoint is still the one of 300
  ASSERT_EQ(run(base + "/split", deck_text(900), false, 600), 137);
  ASSERT_EQ(run(base + "/split", deck_text(900), true), 0);
  const io::TimeSeries whole = io::read_timeseries(base + "/whole/timeseries.h5");
  const io::TimeSeries split = io::read_timeseries(base + "/split/timeseries.h5");
  EXPECT_EQ(whole.rows(), 900u / 50 + 1);
  EXPECT_TRUE(same_series(whole, split));
  // every snapshot (0, 250, ..., 750) is in the collection, those before the restart too
  const std::string xmf = test::read_text(base + "/split/snapshots.xmf");
  for (const char* name : {"snapshot_000000000.h5", "snapshot_000000250.h5", "snapshot_000000500.h5",
                           "snapshot_000000750.h5"})
    EXPECT_GT(test::count(xmf, name), 0) << name << " in\n" << xmf;
  EXPECT_EQ(xmf, test::read_text(base + "/whole/snapshots.xmf"));
  fs::remove_all(base);
}

TEST(RestartIntegrity, AnotherPhysicsIsRefusedNamingTheKeyAndBothValues) {
  const std::string base = base_dir("other_physics");
  ASSERT_EQ(run(base, deck_text(300), false), 0);
  struct Change {
    const char* key;
    std::string deck;
    const char* before;
    const char* now;
  };
  const Change changes[] = {
      {"contact.mu", deck_text(600, "[contact]\nmu = 10\n"), "0.5", "10"},
      {"shear.rate", std::string(deck_text(600)).replace(deck_text(600).find("2.5e-3"), 6, "1e-2"), "0.0025", "0.01"},
      {"run.dt", std::string(deck_text(600)).replace(deck_text(600).find("dt = 0.02"), 9, "dt = 0.01"), "0.02", "0.01"},
      {"system.phi", std::string(deck_text(600)).replace(deck_text(600).find("0.84"), 4, "0.83"), "0.84", "0.83"},
  };
  for (const auto& c : changes) {
    try {
      run(base, c.deck, true);
      ADD_FAILURE() << c.key << ": the restart went on";
    } catch (const DeckError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.key(), c.key) << m;
      EXPECT_NE(m.find(std::string(c.key) + ": " + c.before + " in the checkpoint, " + c.now + " in this deck"),
                std::string::npos)
          << m;
    }
  }
  // what may change: run.steps / run.strain (extending), output keys
  EXPECT_EQ(run(base, deck_text(400, "").replace(deck_text(400).find("timeseries_every = 50"), 21,
                                                   "timeseries_every = 25"),
                true),
            0);
  fs::remove_all(base);
}

TEST(RestartIntegrity, ACheckpointPastTheDecksEndIsRefused) {
  const std::string base = base_dir("past_end");
  ASSERT_EQ(run(base, deck_text(600), false), 0);
  try {
    run(base, deck_text(300), true);
    ADD_FAILURE() << "restart at step 600 of a 300-step deck went on";
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), "run.strain") << e.what();
    EXPECT_NE(std::string(e.what()).find("at step 600"), std::string::npos) << e.what();
  }
  fs::remove_all(base);
}

}  // namespace
