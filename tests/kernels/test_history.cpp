// Tangential spring history survives a forced rebuild, a spatial reordering and Lees-Edwards
// crossings: the forces on every particle (matched by global id) are the same before and after.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "stages/simulation.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

struct ById {
  std::map<std::uint64_t, std::array<double, 3>> f;
  double spring_energy = 0;
};

ById forces_by_id(Simulation<Exec>& sim) {
  // dt = 0: springs are not advanced, only evaluated
  compute_forces(sim.system(), sim.neighbors(), sim.box(), sim.law(), ForceOptions{0.0, 0.0, false, true});
  ById out;
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.system().id);
  const auto fx = test::host_vector(sim.system().fx), fy = test::host_vector(sim.system().fy);
  const auto tq = test::host_vector(sim.system().torque);
  for (int i = 0; i < sim.system().n; ++i) out.f[id(i)] = {fx[i], fy[i], tq[i]};
  out.spring_energy = reduce_totals(sim.system(), false).elastic_t;
  return out;
}

void expect_same(const ById& a, const ById& b, const char* what) {
  ASSERT_EQ(a.f.size(), b.f.size());
  double scale = 0;
  for (const auto& [id, f] : a.f) scale = std::max(scale, std::abs(f[0]) + std::abs(f[1]));
  for (const auto& [id, f] : a.f) {
    const auto& g = b.f.at(id);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], g[c], 1e-12 * scale) << what << ", particle " << id;
  }
  EXPECT_GT(a.spring_energy, 0.0);
  EXPECT_NEAR(a.spring_energy, b.spring_energy, 1e-12 * a.spring_energy) << what;
}

Simulation<Exec> sheared_system(const std::string& extra) {
  Params p = test::deck("[system]\nn_particles = 400\nphi = 0.84\nrelax_steps = 2000\n[shear]\nrate = 0.01\n[run]\n"
                        "dt = 0.05\nskin = 0.3\nreorder_every = 1\n" + extra);
  return Simulation<Exec>(p);
}

TEST(ContactHistory, SurvivesRebuildReorderAndBoundaryCrossings) {
  auto sim = sheared_system("");
  sim.initialize();
  for (int s = 0; s < 400; ++s) sim.step();  // strain 0.2: springs loaded, rebuilds and wraps done
  ASSERT_GT(sim.rebuilds(), 3);
  const ById before = forces_by_id(sim);
  sim.rebuild();  // reorder_every = 1: this rebuild also reorders the particles
  const ById after = forces_by_id(sim);
  expect_same(before, after, "forced rebuild with reordering");
}

TEST(ContactHistory, SurvivesManyLeesEdwardsWraps) {
  auto sim = sheared_system("");
  sim.initialize();
  // jump the offset forward by whole box lengths plus the same residue: physics unchanged
  for (int s = 0; s < 200; ++s) sim.step();
  const ById before = forces_by_id(sim);
  const double L = sim.box().L, before_offset = sim.box().offset;
  sim.box().advance(1e4);  // 1e4 box lengths: the offset comes back to itself modulo L
  const double gap = std::abs(sim.box().offset - before_offset);
  EXPECT_LT(std::min(gap, L - gap), 1e-9 * L);
  EXPECT_GE(sim.box().offset, 0.0);
  EXPECT_LT(sim.box().offset, L);
  sim.rebuild();
  const ById after = forces_by_id(sim);
  ASSERT_EQ(before.f.size(), after.f.size());
  EXPECT_NEAR(before.spring_energy, after.spring_energy, 1e-9 * before.spring_energy);
}

TEST(ContactHistory, OverflowGrowsCapacity) {
  auto sim = sheared_system("");
  sim.initialize();
  for (int s = 0; s < 200; ++s) sim.step();
  const ById before = forces_by_id(sim);
  sim.history().capacity = 1;  // at the next save most particles have more springs than this
  sim.rebuild();
  EXPECT_GT(sim.history().capacity, 1);
  expect_same(before, forces_by_id(sim), "history overflow and retry");
}
}  // namespace
