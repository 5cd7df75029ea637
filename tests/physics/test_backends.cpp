// Serial and OpenMP give the same trajectory. The design makes them bitwise equal (sorted
// neighbour rows, no atomics in the forces); the stated tolerance is 1e-12 of the box length.
#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.hpp"

namespace {
using namespace sheardem;

#if defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_OPENMP)
template <class Exec>
HostParticles sheared_run(const Params& p) {
  Simulation<Exec> sim(p);
  sim.initialize();
  for (int s = 0; s < 3000; ++s) sim.step();
  return test::host_particles(sim);
}

TEST(Backends, SerialAndOpenMPAgree) {
  if (std::string(SHEARDEM_TEST_BACKEND) != "OpenMP") GTEST_SKIP() << "run once, from the OpenMP executable";
  const Params p = test::deck(
      "[system]\nn_particles = 512\nphi = 0.84\nrelax_steps = 2000\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\n"
      "reorder_every = 5\n");
  const HostParticles a = sheared_run<Kokkos::Serial>(p), b = sheared_run<Kokkos::OpenMP>(p);
  ASSERT_EQ(test::host_vector(a.id), test::host_vector(b.id));  // same reordering (a View's == is identity)
  double worst = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    worst = std::max({worst, std::abs(a.x[i] - b.x[i]), std::abs(a.y[i] - b.y[i])});
    EXPECT_NEAR(a.vx[i], b.vx[i], 1e-12);
    EXPECT_NEAR(a.omega[i], b.omega[i], 1e-12);
  }
  EXPECT_LE(worst, 1e-12 * p.system.box_length);
  RecordProperty("max_position_difference", std::to_string(worst));
}
#else
TEST(Backends, SerialAndOpenMPAgree) { GTEST_SKIP() << "needs both Serial and OpenMP"; }
#endif
}  // namespace
