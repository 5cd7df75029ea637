// Velocity Verlet is time reversible when the forces depend on positions only: K steps forward,
// every velocity and spin negated, K steps more, and each disk is back where it started (up to
// the rounding of the steps, far below 1e-10 d_m for this short, mildly chaotic run). The deck
// cannot state a conservative contact (it requires 0 < e_n < 1, eta_n > 0), so the test takes a
// deck's contact and zeroes the dashpots and the friction in Params; no shear, because the affine
// shift of the drift uses the height before the move and is not reversed by negating velocities.
// Neighbour rebuilds and reorderings happen on the way (they must change nothing).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <variant>

#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

std::map<std::uint64_t, std::array<double, 2>> positions_by_id(Simulation<Exec>& sim) {
  const HostParticles h = test::host_particles(sim);
  std::map<std::uint64_t, std::array<double, 2>> out;
  for (std::size_t i = 0; i < h.id.size(); ++i) out[h.id[i]] = {h.x[i], h.y[i]};
  return out;
}

// c -> -c and w -> -w in place: the forces of the current positions stay, as a step expects
void reverse_velocities(Simulation<Exec>& sim) {
  auto& s = sim.system();
  for (auto* v : {&s.vx, &s.vy, &s.omega}) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), *v);
    for (std::size_t i = 0; i < h.extent(0); ++i) h(i) = -h(i);
    Kokkos::deep_copy(*v, h);
  }
}

TEST(Integrator, ForwardThenBackwardReturnsEveryDisk) {
  Params p = test::deck("[system]\nn_particles = 256\nphi = 0.82\nrelax_steps = 0\n"
                        "[shear]\nrate = 0\n[run]\ndt = 0.05\nsteps = 1\nskin = 0.2\nreorder_every = 2\n");
  p.contact.eta_n = p.contact.eta_t = 0.0;  // no dashpots
  p.contact.mu = 0.0;                       // no friction: no springs, no history
  Simulation<Exec> sim(p);
  ASSERT_FALSE(sim.law().frictional());
  ASSERT_EQ(std::get<HookeLaw>(sim.law().law).eta_n, 0.0);
  sim.initialize();  // unrelaxed random disks: overlaps everywhere, so the forces do work

  // random velocities and spins (spins are free here, yet must come back too)
  Rng rng(99);
  HostParticles h = test::host_particles(sim);
  for (std::size_t i = 0; i < h.x.size(); ++i) {
    h.vx[i] = 0.1 * (rng.uniform() - 0.5);
    h.vy[i] = 0.1 * (rng.uniform() - 0.5);
    h.omega[i] = 0.1 * (rng.uniform() - 0.5);
  }
  sim.set_particles(h);
  sim.begin_shear();  // forces of the start positions
  const auto start = positions_by_id(sim);
  const double L = sim.box().L;

  const int K = 600;
  for (int s = 0; s < K; ++s) sim.step();
  const auto middle = positions_by_id(sim);
  double moved = 0;
  for (const auto& [id, r] : start) {
    double dx = middle.at(id)[0] - r[0], dy = middle.at(id)[1] - r[1];
    sim.box().minimum_image(dx, dy);
    moved = std::max(moved, std::hypot(dx, dy));
  }
  EXPECT_GT(moved, 0.5) << "the disks must travel for the test to mean anything";
  EXPECT_GT(sim.rebuilds(), 3);

  reverse_velocities(sim);
  for (int s = 0; s < K; ++s) sim.step();
  const auto end = positions_by_id(sim);
  ASSERT_EQ(end.size(), start.size());
  double worst = 0;
  std::uint64_t worst_id = 0;
  for (const auto& [id, r] : start) {
    double dx = end.at(id)[0] - r[0], dy = end.at(id)[1] - r[1];
    sim.box().minimum_image(dx, dy);  // a disk may have crossed the boundary and come back
    if (std::hypot(dx, dy) > worst) {
      worst = std::hypot(dx, dy);
      worst_id = id;
    }
  }
  EXPECT_LT(worst, 1e-10) << "disk " << worst_id << " is " << worst << " from its start (box " << L
                          << ", largest excursion " << moved << ")";
}

}  // namespace
