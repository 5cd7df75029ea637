// A scene pays only for what it models (physics/contact_law.hpp, Modelled; contact_model.hpp): the
// force kernels compiled without friction (no springs, no tangential part, no torques), without
// rotation (no torques) or without the energy budget (no budget columns) give, bit for bit, the
// state of the whole law where the physics is the same: mu = 0 against a law whose tangential part
// is zero (no tangential spring nor dashpot), on both force shapes, through rebuilds and reorders.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

// The run's state in id order, as bits: positions, velocities, spins, forces, torques, then the
// springs of the list's rows and the energy budget.
struct State {
  std::vector<std::uint64_t> particles, torques, springs, budget;
};

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

State state_of(Simulation<Exec>& sim) {
  const HostParticles h = test::host_particles(sim);
  State s;
  for (const std::size_t i : test::id_order(h)) {
    for (double v : {h.x[i], h.y[i], h.vx[i], h.vy[i], h.omega[i], h.fx[i], h.fy[i]}) s.particles.push_back(bits(v));
    s.torques.push_back(bits(h.torque[i]));
  }
  auto& list = sim.neighbors();
  const auto springs = list.springs.rows();
  auto sx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), springs.x);
  auto sy = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), springs.y);
  for (std::size_t i = 0; i < sx.extent(0); ++i)
    for (std::size_t k = 0; k < sx.extent(1); ++k)
      if (sx(i, k) != 0.0 || sy(i, k) != 0.0) s.springs.push_back(bits(sx(i, k)) ^ bits(sy(i, k)));
  const EnergyBudget& e = sim.energy();
  for (double v : {e.work, e.diss_normal, e.diss_tangential, e.diss_sliding, e.kinetic0, e.elastic0})
    s.budget.push_back(bits(v));
  return s;
}

// A sheared packing of 400 disks, 1500 steps with rebuilds and reorders, output rows every 100.
State run(const std::string& contact, ForceKernel kernel, bool cut, const std::string& extra = "") {
  const Params p = test::deck(
      "[system]\nn_particles = 400\nphi = 0.84\nrelax_steps = 600\nseed = 7\n[contact]\n" + contact +
      "\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\nreorder_every = 2\n" + extra);
  Simulation<Exec> sim(p);
  sim.use_force_kernel(kernel);
  sim.cut_unmodelled(cut);
  sim.initialize();
  for (int s = 1; s <= 1500; ++s) {
    sim.step(s % 100 == 0);
    if (s % 100 == 0) (void)sim.record();
  }
  EXPECT_GT(sim.rebuilds(), 3);
  return state_of(sim);
}

std::vector<ForceKernel> shapes() {
  if (default_force_kernel<Exec>() == ForceKernel::newton) return {ForceKernel::gather, ForceKernel::newton};
  return {ForceKernel::gather};
}
const char* name(ForceKernel k) { return k == ForceKernel::gather ? "gather" : "newton"; }

TEST(SceneCuts, FrictionlessIsTheLawWithoutATangentialPartBitForBit) {
  for (const std::string law : {"hooke", "hertz"}) {
    for (ForceKernel k : shapes()) {
      const std::string l = "law = \"" + law + "\"\n";
      const State cut = run(l + "mu = 0", k, true);
      // the whole law, its tangential part computed (and zero: no spring, no dashpot)
      const State whole = run(l + "mu = 0.5\nkt_over_kn = 0\netat_over_etan = 0", k, false);
      EXPECT_TRUE(cut.particles == whole.particles) << law << ", " << name(k);
      EXPECT_TRUE(cut.torques == whole.torques) << law << ", " << name(k);
      EXPECT_TRUE(cut.budget == whole.budget) << law << ", " << name(k);
      EXPECT_TRUE(cut.springs.empty() && whole.springs.empty()) << law << ", " << name(k);
    }
  }
}

TEST(SceneCuts, WithoutRotationTheTorquesAreNotSummedAndNothingElseMoves) {
  for (ForceKernel k : shapes()) {
    const State cut = run("rotation = false", k, true), whole = run("rotation = false", k, false);
    EXPECT_TRUE(cut.particles == whole.particles) << name(k);
    EXPECT_TRUE(cut.springs == whole.springs) << name(k);
    EXPECT_FALSE(cut.springs.empty());
    EXPECT_TRUE(cut.budget == whole.budget) << name(k);
    for (std::uint64_t t : cut.torques) EXPECT_EQ(t, 0u) << name(k);  // not summed: 0
    bool any = false;
    for (std::uint64_t t : whole.torques) any |= t != 0u;
    EXPECT_TRUE(any) << name(k) << ": the whole law's torques (which the spins never see)";
  }
}

TEST(SceneCuts, WithoutTheBudgetTheDynamicsAreTheSame) {
  for (ForceKernel k : shapes()) {
    const State kept = run("", k, true), off = run("", k, true, "[output]\nenergy_budget = false\n");
    EXPECT_TRUE(kept.particles == off.particles) << name(k);
    EXPECT_TRUE(kept.torques == off.torques) << name(k);
    EXPECT_TRUE(kept.springs == off.springs) << name(k);
  }
}

}  // namespace
