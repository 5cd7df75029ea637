// Hard cases, each a short bounded run: the run completes with finite state, or stops with a
// SimulationError that says why. Never a NaN run, never a lost particle. Each case says which of
// the two it must do, so a regression that stops a good run fails, and a run that must stop (the
// watchdog, stages/watchdog.hpp, read at each row as the run does) names the quantity.
#include <gtest/gtest.h>

#include <cmath>

#include "stages/watchdog.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

void expect_sane(Simulation<Exec>& sim) {
  const HostParticles h = test::host_particles(sim);
  const double L = sim.box().L;
  ASSERT_EQ(h.x.size(), std::size_t(sim.params().system.n_particles));
  for (std::size_t i = 0; i < h.x.size(); ++i) {
    ASSERT_TRUE(std::isfinite(h.vx[i]) && std::isfinite(h.vy[i]) && std::isfinite(h.omega[i])) << i;
    ASSERT_TRUE(h.x[i] >= 0 && h.x[i] < L && h.y[i] >= 0 && h.y[i] < L) << "particle " << i << " left the box";
  }
}

struct Case {
  const char* name;
  const char* toml;
  int steps;
  bool must_complete;      // false: must stop with a SimulationError
  const char* names = "";  // the quantity a stop must name
  double dt = 0;           // > 0: run.dt set past the deck's validation (the deck refuses it)
};

// issue 26's deck: every key in its range, a tangential dashpot 10 times the normal one and no spring
constexpr const char* kStickyDashpot = "[contact]\netat_over_etan = 10\nkt_over_kn = 0\nmu = 10\n";

class HardCase : public ::testing::TestWithParam<Case> {};

TEST_P(HardCase, CompletesOrStopsClearly) {
  const Case c = GetParam();
  Params p = test::deck(std::string("[system]\nn_particles = 256\n") + c.toml);
  if (c.dt > 0) p.run.dt = c.dt;
  Simulation<Exec> sim(p);
  // as the run does: the watchdog at every time-series row (here every 100 steps), step 0 included
  auto row = [&sim] {
    const Totals t = sim.record();
    check_health(sim, t, row_context(sim));
  };
  try {
    sim.initialize();
    row();
    for (int s = 1; s <= c.steps; ++s) {
      sim.step(s % 100 == 0);
      if (s % 100 == 0) row();
    }
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.names), std::string::npos) << e.what();
    EXPECT_FALSE(c.must_complete) << "stopped at step " << sim.step_count() << ": " << e.what();
    return;
  }
  EXPECT_TRUE(c.must_complete) << "ran " << c.steps << " steps where it must stop";
  expect_sane(sim);
  const Totals t = sim.record();
  EXPECT_TRUE(std::isfinite(t.pxx + t.pyy + t.mcxx));
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, HardCase,
    ::testing::Values(Case{"phi090", "phi = 0.90\n[run]\ndt = 0.02\n", 2000, true},
                      Case{"phi070", "phi = 0.70\n[run]\ndt = 0.02\n", 2000, true},
                      Case{"slow", "[shear]\nrate = 2.5e-7\n[run]\ndt = 0.02\n", 2000, true},
                      Case{"fast", "[shear]\nrate = 2.5e-2\n[run]\ndt = 0.02\n", 4000, true},
                      Case{"heavy_overlap", "phi = 0.88\nrelax_steps = 0\n[run]\ndt = 0.02\n", 2000, true},
                      Case{"near_dt_limit", "[run]\ndt = 1.3\n", 2000, true},
                      // Blow-ups that stay finite (issue 26): each deck refuses its dt (dt_max, with the
                      // tangential dashpot and spring), so dt is set past the deck; the watchdog stops them.
                      Case{"tangential_dashpot_dt186", kStickyDashpot, 2000, false, "temperature", 1.86},
                      Case{"tangential_dashpot_dt1", kStickyDashpot, 2000, false, "energy residual", 1.0},
                      Case{"tangential_dashpot_dt05", kStickyDashpot, 2000, false, "energy residual", 0.5},
                      Case{"dt25", "", 2000, false, "energy residual", 2.5}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// Lees-Edwards offset after a total strain of 20 and of 1e4 (many wraps): same physics as the
// offset reduced modulo L, run on without trouble.
class LargeStrain : public ::testing::TestWithParam<double> {};

TEST_P(LargeStrain, OffsetStaysValid) {
  const double strain = GetParam();
  const Params p = test::deck("[system]\nn_particles = 256\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  const double dgamma = p.shear.rate * p.run.dt;
  const auto steps = std::int64_t(strain / dgamma);
  for (std::int64_t s = 0; s < steps / 1000; ++s) sim.box().advance(1000 * dgamma);  // as 1000-step jumps
  sim.set_clock(steps, 0);
  EXPECT_NEAR(sim.strain(), strain, dgamma);
  const double L = sim.box().L;
  EXPECT_GE(sim.box().offset, 0.0);
  EXPECT_LT(sim.box().offset, L);
  const double expected = std::fmod(double(steps / 1000) * 1000 * dgamma * L, L);
  const double gap = std::abs(sim.box().offset - expected);
  EXPECT_LT(std::min(gap, L - gap), 1e-6 * L);  // equal modulo L
  sim.request_rebuild();
  for (int s = 0; s < 2000; ++s) sim.step();
  expect_sane(sim);
}

INSTANTIATE_TEST_SUITE_P(Strains, LargeStrain, ::testing::Values(20.0, 1e4));

TEST(HardCase, DtAboveTheStabilityBoundIsRejectedWithTheBound) {
  try {
    test::deck("[run]\ndt = 2.5\n");
    FAIL() << "dt = 2.5 accepted";
  } catch (const DeckError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("dt"), std::string::npos) << m;
    EXPECT_NE(m.find("1.316"), std::string::npos) << m;  // the computed bound, ~1.316 t_m (tangential mode)
  }
}

// issue 26's deck at dt = 1.86 (below the old bound, which ignored the tangential dashpot) is now
// refused before the run, with the dashpot's bound 2 / (6 * 6 eta_t) ~ 0.218 t_m.
TEST(HardCase, TangentialDashpotBoundsDt) {
  try {
    test::deck(std::string(kStickyDashpot) + "[run]\ndt = 1.86\n");
    FAIL() << "dt = 1.86 accepted with eta_t = 10 eta_n";
  } catch (const DeckError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stability bound dt_max = 0.218"), std::string::npos) << m;
  }
}
}  // namespace
