// The cell-list Verlet list against an O(N^2) brute force, with the Lees-Edwards offset at
// several non-integer strains, rows sorted before comparing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stages/simulation.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

std::vector<std::vector<int>> brute_force(const std::vector<double>& x, const std::vector<double>& y,
                                          const std::vector<double>& d, const Box& box, double skin) {
  const int n = int(x.size());
  std::vector<std::vector<int>> rows(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      // all nine images, no minimum-image shortcut
      double best = 1e300;
      for (int iy = -1; iy <= 1; ++iy) {
        for (int ix = -2; ix <= 2; ++ix) {
          const double dx = x[i] - (x[j] + iy * box.offset + ix * box.L), dy = y[i] - (y[j] + iy * box.L);
          best = std::min(best, dx * dx + dy * dy);
        }
      }
      const double rc = 0.5 * (d[i] + d[j]) + skin;
      if (best < rc * rc) rows[i].push_back(j);
    }
  }
  return rows;
}

class NeighborListTest : public ::testing::TestWithParam<double> {};

TEST_P(NeighborListTest, EqualsBruteForceWithLeesEdwardsOffset) {
  const double strain = GetParam();
  Params p = test::deck("[system]\nn_particles = 600\nphi = 0.8\n[run]\nskin = 0.4\nreorder_every = 0\n");
  Simulation<Exec> sim(p);
  Rng rng(7);
  sim.set_particles(random_configuration(600, p.system.d_small, p.system.d_large, p.system.box_length, rng));
  sim.box().offset = std::fmod(strain * p.system.box_length, p.system.box_length);
  sim.rebuild();
  const auto x = test::host_vector(sim.system().x), y = test::host_vector(sim.system().y);
  const auto d = test::host_vector(sim.system().diameter);
  const auto expected = brute_force(x, y, d, sim.box(), p.run.skin);
  auto& list = sim.neighbors();
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neighbors);
  std::size_t pairs = 0;
  for (int i = 0; i < 600; ++i) {
    std::vector<int> row;
    for (int k = 0; k < cnt(i); ++k) row.push_back(nb(i, k));
    EXPECT_TRUE(std::is_sorted(row.begin(), row.end()));
    ASSERT_EQ(row, expected[i]) << "particle " << i << " at strain " << strain;
    pairs += row.size();
  }
  EXPECT_GT(pairs, 600u);  // the test saw real neighbours
}

INSTANTIATE_TEST_SUITE_P(Strains, NeighborListTest, ::testing::Values(0.0, 0.137, 0.5, 0.731, 1.25, 20.3));

TEST(NeighborList, GrowsWhenARowOverflows) {
  Params p = test::deck("[system]\nn_particles = 400\nphi = 0.84\n[run]\nskin = 1.5\n");
  Simulation<Exec> sim(p);
  sim.neighbors().capacity = 2;  // far too small: must grow, not drop
  Rng rng(3);
  sim.set_particles(random_configuration(400, p.system.d_small, p.system.d_large, p.system.box_length, rng));
  sim.rebuild();
  EXPECT_GT(sim.neighbors().capacity, 2);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.neighbors().count);
  int most = 0;
  for (int i = 0; i < 400; ++i) most = std::max(most, cnt(i));
  EXPECT_LE(most, sim.neighbors().capacity);
  EXPECT_GT(most, 2);
}
}  // namespace

// The newton kernel's near slots (neighbor_list.hpp) leave out pairs apart by more than the margin
// and are selected again once the travel bound, twice the largest move per step plus the shear's,
// reaches the margin. The hardest case for the bound: two disks coming head-on at equal speed,
// everything else at rest, no shear. Their gap at a selection lies between the margin and twice it,
// so a bound of one move per step would miss their contact for steps (they would pass into each
// other with no force); the run must be the one of an infinite margin (every owner slot) bit for bit.
TEST(NearSlots, AHeadOnPairIsSelectedInTime) {
  if (default_force_kernel<Exec>() != ForceKernel::newton) GTEST_SKIP() << "near slots are the newton kernel's (host)";
  const Params p = test::deck(
      "[system]\nn_particles = 64\nphi = 0.05\ndiameter_ratio = 1\nrelax_steps = 0\n[shear]\nrate = 0\n"
      "[run]\ndt = 0.05\nsteps = 600\nskin = 0.6\nreorder_every = 0\n");
  const double L = p.system.box_length, spacing = L / 8.0, v = 0.03, gap0 = 0.29, margin = 0.15;
  auto run = [&](double near_margin) {
    Simulation<Exec> sim(p);
    sim.fix_near_margin(near_margin);
    Rng rng(1);
    HostParticles h = random_configuration(64, p.system.d_small, p.system.d_large, L, rng);
    for (int i = 0; i < 64; ++i) {  // a lattice at rest, far apart
      h.x[i] = spacing * (0.5 + i % 8);
      h.y[i] = spacing * (0.5 + i / 8);
      h.vx[i] = h.vy[i] = h.omega[i] = 0.0;
    }
    h.x[1] = h.x[0] + h.diameter[0] + gap0;  // the pair: 0 to the right, 1 to the left
    h.vx[0] = v;
    h.vx[1] = -v;
    sim.set_particles(h);
    sim.begin_shear();
    for (int s = 0; s < 600; ++s) sim.step();
    if (near_margin < 1.0) {
      EXPECT_GT(sim.near_selections(), 2);
    }
    return test::host_particles(sim);
  };
  const HostParticles all = run(std::numeric_limits<double>::infinity()), near = run(margin);
  ASSERT_LT(all.vx[0], 0.0) << "the pair did not collide";  // (bounced: a restitution below 1)
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(near.x[i], all.x[i]) << "disk " << i;
    EXPECT_EQ(near.vx[i], all.vx[i]) << "disk " << i;
  }
}
