// The large-k plateau of a real (short) sheared run equals L^2 T (issue 4): at k >> 2 pi / d_m
// the cross terms of |sum_i c_i exp(-i k.r_i)|^2 average out and E -> (m L^2 / 2N) sum |c_i|^2.
// Also the in-situ API the run loop uses: SpectrumAccumulator::sample(System, Box, strain).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "spectrum/spectrum.hpp"
#include "support/fixtures.hpp"

namespace sheardem::spectrum {
namespace {

using Exec = TEST_EXECSPACE;

TEST(SpectrumPlateau, LargeKOfARealRunIsLSquaredT) {
  Params p = test::deck("[system]\nn_particles = 512\nrelax_steps = 2000\n[shear]\nrate = 2.5e-3\n"
                        "[run]\ndt = 4e-3\nsteps = 4000\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  Options o;
  o.grid = 256;  // k_max = pi 256 / L ~ 36 for L ~ 22
  o.tolerance = 1e-4;
  const double L = sim.box().L;
  SpectrumAccumulator<Exec> acc(sim.system().n, L, sim.system().mass, o);
  for (int s = 1; s <= 4000; ++s) {
    sim.step();
    if (s >= 2500 && s % 500 == 0) acc.sample(sim.system(), sim.box(), p.shear.rate * p.run.dt * s);
  }
  const auto& st = acc.statistics();
  ASSERT_EQ(st.samples(), 4);
  const double plateau = L * L * st.mean_temperature();
  ASSERT_GT(plateau, 0.0);
  const auto E = st.shell_mean();
  double sum = 0;
  int n = 0;
  for (int j = 0; j < st.shells(); ++j) {
    const double k = 2.0 * kPi / L * (j + 1);
    if (k < 12.0 || k > 34.0) continue;  // well beyond the first peak of the structure (k ~ 2 pi)
    sum += E[j];
    ++n;
  }
  ASSERT_GT(n, 10);
  std::printf("plateau %g, L^2 T %g, shells %d\n", sum / n, plateau, n);
  EXPECT_NEAR(sum / n / plateau, 1.0, 0.1) << "plateau " << sum / n << " vs L^2 T = " << plateau;
  EXPECT_LT(st.max_error_estimate(), 1e-4);
}

// The wrapper the run loop uses: samples only on `every` inside the window, writes the file.
TEST(SpectrumPlateau, InSituSamplesTheDeckWindow) {
  Params p = test::deck("[system]\nn_particles = 64\nrelax_steps = 200\n[shear]\nrate = 2.5e-3\n"
                        "[run]\ndt = 4e-3\nsteps = 400\n[spectrum]\nenabled = true\ngrid = 8\n"
                        "strain_min = 0.001\nstrain_max = 0.003\nevery = 25\nfile = \"spec_test.h5\"\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  InSituSpectrum<Exec> in(p.spectrum, sim.system().n, sim.box().L, sim.system().mass);
  ASSERT_TRUE(in.enabled());
  for (int s = 1; s <= 400; ++s) {
    sim.step();
    in.after_step(s, p.shear.rate * p.run.dt * s, sim.system(), sim.box());
  }
  // strain = 1e-5 s: steps 100 .. 300 every 25 -> 9 samples
  EXPECT_EQ(in.samples(), 9);
  const std::string path = in.finish(".", "deck");
  EXPECT_EQ(path, "./spec_test.h5");
  std::remove(path.c_str());
  InSituSpectrum<Exec> off(Params{}.spectrum, 64, 10.0, 1.0);
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(off.finish(".", ""), "");
}

}  // namespace
}  // namespace sheardem::spectrum
