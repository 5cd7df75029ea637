// The golden trajectory: a digest (FNV-1a over the bits) of positions, velocities, spins, forces,
// springs (by pair of ids) and the energy budget after a fixed sheared run. Recorded before the
// refactors of #13 and the kernels of #15; a change that moves any of those bits fails here.
// A deliberate change of the arithmetic (a new summation order) must say so and record anew.
// The gather kernel (pairs + gather: the GPU's and the reference summation order) is pinned on
// every backend; the CPU's Newton kernel (if any) has its own digest and must stay within 1e-12
// of the reference (test_backends checks Serial against OpenMP).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <vector>

#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void add(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    for (int k = 0; k < 8; ++k) {
      h ^= (b >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
};

// Digest of the run's state in id order (so the reordering does not enter, only its effects).
std::uint64_t digest(Simulation<Exec>& sim) {
  const HostParticles h = test::host_particles(sim);
  const std::size_t n = h.x.size();
  std::vector<std::size_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[std::size_t(h.id[i])] = i;
  Digest d;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    for (double v : {h.x[i], h.y[i], h.vx[i], h.vy[i], h.omega[i], h.fx[i], h.fy[i], h.torque[i]}) d.add(v);
  }
  // springs by pair of ids (owner first), wherever the list keeps them
  auto& list = sim.neighbors();
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neighbors);
  auto sx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.spring_x);
  auto sy = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.spring_y);
  std::vector<std::tuple<std::uint64_t, std::uint64_t, double, double>> springs;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < count(i); ++k)
      if (sx(i, k) != 0.0 || sy(i, k) != 0.0) springs.emplace_back(h.id[i], h.id[nb(i, k)], sx(i, k), sy(i, k));
  std::sort(springs.begin(), springs.end());
  for (const auto& [a, b, x, y] : springs) {
    d.add(double(a));
    d.add(double(b));
    d.add(x);
    d.add(y);
  }
  return d.h;
}

// The energy budget: sums over particles, whose order of addition depends on the backend's
// reduction (so it is pinned on Serial only).
std::uint64_t budget_digest(const Simulation<Exec>& sim) {
  const EnergyBudget& e = sim.energy();
  Digest d;
  for (double v : {e.work, e.diss_normal, e.diss_tangential, e.diss_sliding, e.kinetic0, e.elastic0}) d.add(v);
  return d.h;
}

struct Golden {
  std::uint64_t state, budget;
};

Golden golden_run(const std::string& extra = "") {
  const Params p = test::deck(
      "[system]\nn_particles = 400\nphi = 0.84\nrelax_steps = 600\nseed = 7\n[shear]\nrate = 2.5e-3\n"
      "[run]\ndt = 0.02\nreorder_every = 2\n" + extra);
  Simulation<Exec> sim(p);
  sim.initialize();
  for (int s = 1; s <= 1500; ++s) {
    sim.step(s % 100 == 0);
    if (s % 100 == 0) (void)sim.totals();  // the budget is flushed as a run's output steps do
  }
  EXPECT_GT(sim.rebuilds(), 3);  // rebuilds, reorderings and history restores are on the way
  return {digest(sim), budget_digest(sim)};
}

// recorded on main at aecd696 (before the rest of #13 and the kernels of #15)
constexpr std::uint64_t kGatherState = 0xcea7a77c667d373full, kGatherBudgetSerial = 0x6fc0af1df2a02ff4ull;

TEST(Golden, GatherKernelTrajectoryUnchanged) {
  const Golden got = golden_run();
  RecordProperty("state_digest", std::to_string(got.state));
  EXPECT_EQ(got.state, kGatherState) << std::hex << "state digest 0x" << got.state << " (recorded 0x" << kGatherState
                                     << ")";
  if (std::string(SHEARDEM_TEST_BACKEND) == "Serial")
    EXPECT_EQ(got.budget, kGatherBudgetSerial)
        << std::hex << "budget digest 0x" << got.budget << " (recorded 0x" << kGatherBudgetSerial << ")";
}

}  // namespace
