// Tangential spring history survives a forced rebuild, a spatial reordering and Lees-Edwards
// crossings: the forces on every particle (matched by global id) are the same before and after.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "stages/simulation.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

struct ById {
  std::map<std::uint64_t, std::array<double, 3>> f;
  double spring_energy = 0;
};

// Every nonzero tangential spring keyed by its pair of global ids (lower id first), seen from
// the lower id: s_ij = -s_ji, so a spring restored with the wrong sign or on the wrong pair shows.
using Springs = std::map<std::pair<std::uint64_t, std::uint64_t>, std::array<double, 2>>;

Springs springs_by_pair(Simulation<Exec>& sim) {
  auto& list = sim.neighbors();
  const auto springs = list.springs.rows();
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.system().id);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto half = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.first_owned);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neighbors);
  auto sx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), springs.x);
  auto sy = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), springs.y);
  Springs out;
  for (int i = 0; i < sim.system().n; ++i) {
    for (int k = half(i); k < cnt(i); ++k) {  // owner slots: where the springs live
      if (sx(i, k) == 0.0 && sy(i, k) == 0.0) continue;
      const std::uint64_t a = id(i), b = id(nb(i, k));
      const double sign = a < b ? 1.0 : -1.0;
      out[{std::min(a, b), std::max(a, b)}] = {sign * sx(i, k), sign * sy(i, k)};
    }
  }
  return out;
}

void expect_same_springs(const Springs& a, const Springs& b, const char* what) {
  ASSERT_GT(a.size(), 100u) << what << ": too few loaded springs to test";
  ASSERT_EQ(a.size(), b.size()) << what;
  double scale = 0;
  for (const auto& [pair, s] : a) scale = std::max(scale, std::hypot(s[0], s[1]));
  for (const auto& [pair, s] : a) {
    const auto it = b.find(pair);
    ASSERT_NE(it, b.end()) << what << ": spring of " << pair.first << "-" << pair.second << " lost";
    EXPECT_NEAR(s[0], it->second[0], 1e-9 * scale) << what << ", pair " << pair.first << "-" << pair.second;
    EXPECT_NEAR(s[1], it->second[1], 1e-9 * scale) << what << ", pair " << pair.first << "-" << pair.second;
  }
}

ById forces_by_id(Simulation<Exec>& sim) {
  // dt = 0: springs are not advanced, only evaluated
  sim.forces(ForceOptions::state());
  ById out;
  auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.system().id);
  const auto fx = test::host_vector(sim.system().fx), fy = test::host_vector(sim.system().fy);
  const auto tq = test::host_vector(sim.system().torque);
  for (int i = 0; i < sim.system().n; ++i) out.f[id(i)] = {fx[i], fy[i], tq[i]};
  out.spring_energy = reduce_totals(sim.system()).elastic_t;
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
  const Springs springs_before = springs_by_pair(sim);
  const double L = sim.box().L, before_offset = sim.box().offset;
  sim.box().advance(1e4);  // 1e4 box lengths: the offset comes back to itself modulo L
  const double gap = std::abs(sim.box().offset - before_offset);
  EXPECT_LT(std::min(gap, L - gap), 1e-9 * L);
  EXPECT_GE(sim.box().offset, 0.0);
  EXPECT_LT(sim.box().offset, L);
  sim.rebuild();  // reorder_every = 1: pairs change owner, so restored springs change sign
  const ById after = forces_by_id(sim);
  const Springs springs_after = springs_by_pair(sim);
  ASSERT_EQ(before.f.size(), after.f.size());
  EXPECT_NEAR(before.spring_energy, after.spring_energy, 1e-9 * before.spring_energy);
  expect_same_springs(springs_before, springs_after, "1e4 Lees-Edwards wraps");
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
