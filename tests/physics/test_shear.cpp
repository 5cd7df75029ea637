// Physics of the simulator on short runs: momentum conservation without shear, the energy budget
// under shear, the mean spin and velocity profile of steady simple shear, SLLOD vs the paper's
// scheme at small rate.
#include <gtest/gtest.h>

#include <cmath>

#include "stages/timeseries_row.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

const char* kDense =
    "[system]\nn_particles = 512\nphi = 0.84\nrelax_steps = 3000\n[run]\ndt = 0.02\nskin = 0.3\n";

TEST(Shear, MomentumIsConservedWithoutShear) {
  Params p = test::deck(std::string(kDense) + "steps = 2000\n[shear]\nrate = 0\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  HostParticles h = test::host_particles(sim);
  Rng rng(11);
  for (std::size_t i = 0; i < h.x.size(); ++i) {
    h.vx[i] = 0.01 * (rng.uniform() - 0.3);  // nonzero total momentum on purpose
    h.vy[i] = 0.01 * (rng.uniform() - 0.6);
    h.omega[i] = 0.01 * (rng.uniform() - 0.5);
  }
  sim.set_particles(h);
  sim.begin_shear();
  auto momentum = [&] {
    const auto vx = test::host_vector(sim.system().vx), vy = test::host_vector(sim.system().vy);
    double px = 0, py = 0, scale = 0;
    for (std::size_t i = 0; i < vx.size(); ++i) {
      px += vx[i];
      py += vy[i];
      scale += std::abs(vx[i]) + std::abs(vy[i]);
    }
    return std::array<double, 3>{px, py, scale};
  };
  const auto p0 = momentum();
  for (int s = 0; s < 2000; ++s) sim.step();
  const auto p1 = momentum();
  EXPECT_NEAR(p1[0], p0[0], 1e-12 * p0[2]);
  EXPECT_NEAR(p1[1], p0[1], 1e-12 * p0[2]);
  EXPECT_GT(sim.rebuilds(), 2);  // particles moved through rebuilds and wraps
}

TEST(Shear, EnergyBudgetCloses) {
  Params p = test::deck(std::string(kDense) + "[shear]\nrate = 2.5e-3\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  const test::Budget e = test::sheared_budget(sim, 4000);  // strain 0.2
  ASSERT_GT(e.work, 0.0);
  EXPECT_GT(e.diss_normal, 0.0);
  EXPECT_GT(e.diss_tangential, 0.0);
  // work = dissipation + change of kinetic and elastic energy, to 1e-3 of the work
  EXPECT_LT(std::abs(e.residual), 1e-3 * e.work) << "work " << e.work << " residual " << e.residual;
}

TEST(Shear, MeanSpinIsHalfTheVorticityAndProfileIsLinear) {
  const double rate = 2.5e-3;
  Params p = test::deck(std::string(kDense) + "[shear]\nrate = 2.5e-3\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  const test::Averages a = test::run_and_average(sim, 8000, 4000);  // strain 0.4, average over 0.2..0.4
  // half the vorticity of u = rate y e_x is -rate/2; rattlers lag, so allow 15%
  EXPECT_NEAR(a.spin, -0.5 * rate, 0.15 * 0.5 * rate);
  EXPECT_GT(a.shear_stress, 0.0);
  // velocity profile: total u_x = c_x + rate y in 8 slabs, slope equal to the rate
  const auto vx = test::host_vector(sim.system().vx), y = test::host_vector(sim.system().y);
  const double L = sim.box().L;
  std::vector<double> sum(8, 0.0), cnt(8, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const int b = std::min(7, int(y[i] / L * 8));
    sum[b] += vx[i] + rate * y[i];
    cnt[b] += 1;
  }
  double sy = 0, su = 0, syy = 0, syu = 0;
  for (int b = 0; b < 8; ++b) {
    const double yc = (b + 0.5) * L / 8, u = sum[b] / cnt[b];
    sy += yc;
    su += u;
    syy += yc * yc;
    syu += yc * u;
  }
  const double slope = (8 * syu - sy * su) / (8 * syy - sy * sy);
  EXPECT_NEAR(slope, rate, 0.1 * rate);
}

TEST(Shear, SllodAgreesWithThePaperSchemeAtSmallRate) {
  const std::string base = std::string(kDense) + "[shear]\nrate = 2.5e-4\n";
  Params paper = test::deck(base + "sllod = false\n"), sllod = test::deck(base + "sllod = true\n");
  Simulation<Exec> a(paper), b(sllod);
  a.initialize();
  b.initialize();
  const test::Averages ma = test::run_and_average(a, 6000, 3000), mb = test::run_and_average(b, 6000, 3000);
  EXPECT_NEAR(ma.shear_stress, mb.shear_stress, 0.02 * std::abs(ma.shear_stress));
  EXPECT_NEAR(ma.pressure, mb.pressure, 0.02 * ma.pressure);
}
}  // namespace
