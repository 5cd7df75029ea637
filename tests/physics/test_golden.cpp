// The golden trajectory: a digest (FNV-1a over the bits) of positions, velocities, spins, forces,
// springs (by pair of ids) and the energy budget after a fixed sheared run. Recorded before the
// refactors of #13 and the kernels of #15; a change that moves any of those bits fails here.
// A deliberate change of the arithmetic (a new summation order) must say so and record anew.
// The gather kernel (pairs + gather: the GPU's and the reference summation order) is pinned on
// every backend; the CPU's Newton kernel (if any) has its own digest and must stay within 1e-12
// of the reference (test_backends checks Serial against OpenMP).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "sheardem/config.hpp"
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
  const std::vector<std::size_t> by_id = test::id_order(h);
  Digest d;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    for (double v : {h.x[i], h.y[i], h.vx[i], h.vy[i], h.omega[i], h.fx[i], h.fy[i], h.torque[i]}) d.add(v);
  }
  // springs by pair of ids (owner first), wherever the list keeps them
  auto& list = sim.neighbors();
  const auto rows = list.springs.rows();  // (brought up to date: the newton kernel's are a stream)
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.neighbors);
  auto sx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.x);
  auto sy = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.y);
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

// The owner slots the newton kernel's flat slots hold now, and all the list's owner slots.
std::pair<long, long> near_and_owned(Simulation<Exec>& sim) {
  auto& list = sim.neighbors();
  auto& l = sim.host_plan();
  auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.count);
  auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.first_owned);
  auto begin = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), l.owned_begin);
  long owned = 0;
  for (std::size_t i = 0; i < count.extent(0); ++i) owned += count(i) - first(i);
  EXPECT_EQ(l.flat_held, begin(begin.extent(0) - 1));  // the count the bench reports
  return {long(l.flat_held), owned};
}

// near_margin < 0: the run's own (adaptive) margin of the near slots; else that margin fixed.
Golden golden_run(ForceKernel kernel, double near_margin = -1.0, std::int64_t* selections = nullptr,
                  long* fewest_near = nullptr) {
  const Params p = test::deck(
      "[system]\nn_particles = 400\nphi = 0.84\nrelax_steps = 600\nseed = 7\n[shear]\nrate = 2.5e-3\n"
      "[run]\ndt = 0.02\nreorder_every = 2\n");
  Simulation<Exec> sim(p);
  sim.use_force_kernel(kernel);
  if (near_margin >= 0.0) sim.fix_near_margin(near_margin);
  sim.initialize();
  for (int s = 1; s <= 1500; ++s) {
    sim.step(s % 100 == 0);
    if (s % 100 == 0) (void)sim.record();  // the budget is flushed as a run's output steps do
    if (fewest_near && kernel == ForceKernel::newton) {
      const auto [near, owned] = near_and_owned(sim);
      if (near < owned && (*fewest_near < 0 || near < *fewest_near)) *fewest_near = near;
    }
  }
  EXPECT_GT(sim.rebuilds(), 3);  // rebuilds, reorderings and history restores are on the way
  if (selections) *selections = sim.near_selections();
  return {digest(sim), budget_digest(sim)};
}

// The arithmetic as written (SHEARDEM_EXACT_ARITHMETIC, CMakeLists.txt: no FMA contraction), so
// one set of digests holds for every build: Release or -O0, -march=native or not, C++17 or C++20.
// History: the digests recorded on main at aecd696, before #13, were 0xcea7a77c667d373f /
// 0x6fc0af1df2a02ff4 for gather, in a build that let g++ contract a * b + c into FMAs where it saw
// fit; the refactors of #13 and the newton kernel of #15 left them unchanged until the contact law
// was written without branches (#15), when FMAs in other places of the new code moved the last bits
// (then 0x4ac6343a0f95bbc1 / 0xe87c40ade7fd3052 for gather). The C++20 build moved them again, which
// is why contraction is now off. The digests below were first recorded from the -O0 sanitizer build
// (no contraction there either) and are met unchanged by the Release builds without contraction.
// They are also the digests of the code before #13 (63b1c31: aecd696 and this test) built with
// -ffp-contract=off: gather 0x39ed5f0d59bff0f2 / 0xc2a2a3a041e10d2e, measured 2026-12-15. In the
// arithmetic as written, the refactors of #13 and the branch-free law of #15 moved no bit.
// The newton kernel has its own summation order (and its stripes: recorded again when they became
// a multiple of 4).
constexpr bool kPinned = SHEARDEM_EXACT_ARITHMETIC;  // off: the bits are the compiler's (skipped, saying so)
// The newton kernel is a host shape (forces.hpp; asking for it on a device throws): its tests skip there.
constexpr bool kNewtonHere = default_force_kernel<Exec>() == ForceKernel::newton;
constexpr const char* kNoNewton = "the newton kernel runs on host backends only";
constexpr std::uint64_t kGatherState = 0x39ed5f0d59bff0f2ull, kGatherBudgetSerial = 0xc2a2a3a041e10d2eull;
// (The newton budget was 0x5eb941cd4128f858 while its cumulative tallies were summed per owner;
// 0xae3fe2e013100fc4 while they were summed per stripe, in slot order, into their own home
// (System::pair_cumulative, folded per step in stripe order); since each stripe's sum goes to the
// cumulative row of its first particle, the one home of both shapes (issue 28), 0x6e1fabc41a2a8911:
// the same terms added in another order each time. Its state digest did not move.)
constexpr std::uint64_t kNewtonState = 0x5eaa448dd7ee1aceull, kNewtonBudgetSerial = 0x6e1fabc41a2a8911ull;

// The run of one kernel against its recorded digests (the budget's on Serial only).
void expect_golden(ForceKernel kernel, std::uint64_t state, std::uint64_t budget_serial) {
  const Golden got = golden_run(kernel);
  ::testing::Test::RecordProperty("state_digest", std::to_string(got.state));
  EXPECT_EQ(got.state, state) << std::hex << "state digest 0x" << got.state << " (recorded 0x" << state << ")";
  if (std::string(SHEARDEM_TEST_BACKEND) == "Serial") {
    EXPECT_EQ(got.budget, budget_serial)
        << std::hex << "budget digest 0x" << got.budget << " (recorded 0x" << budget_serial << ")";
  }
}

TEST(Golden, GatherKernelTrajectoryUnchanged) {
  if (!kPinned) GTEST_SKIP() << "built with FMA contraction (SHEARDEM_EXACT_ARITHMETIC=OFF): no digest to compare";
  expect_golden(ForceKernel::gather, kGatherState, kGatherBudgetSerial);
}

TEST(Golden, NewtonKernelTrajectoryUnchanged) {
  if (!kNewtonHere) GTEST_SKIP() << kNoNewton;
  if (!kPinned) GTEST_SKIP() << "built with FMA contraction (SHEARDEM_EXACT_ARITHMETIC=OFF): no digest to compare";
  expect_golden(ForceKernel::newton, kNewtonState, kNewtonBudgetSerial);
}

// The near slots leave out only pairs apart with no spring, whose terms are exact zeros, and are
// selected again before any of them can touch: every margin gives the newton digests. 0 selects
// at every step (from the positions of that step); 2e-3 d every few steps, so that the travel
// bound is what keeps a closing pair in (a bound too small by the shear's term or a factor 2
// misses contacts here and changes the bits); infinity keeps every owner slot.
TEST(Golden, NearSlotsChangeNoBit) {
  if (!kNewtonHere) GTEST_SKIP() << kNoNewton;
  if (!kPinned) GTEST_SKIP() << "built with FMA contraction (SHEARDEM_EXACT_ARITHMETIC=OFF): no digest to compare";
  for (const double margin : {0.0, 2e-3, std::numeric_limits<double>::infinity()}) {
    std::int64_t selections = 0;
    long fewest = -1;
    const Golden got = golden_run(ForceKernel::newton, margin, &selections, &fewest);
    EXPECT_EQ(got.state, kNewtonState) << std::hex << "margin " << margin << ": state digest 0x" << got.state;
    if (std::string(SHEARDEM_TEST_BACKEND) == "Serial") {
      EXPECT_EQ(got.budget, kNewtonBudgetSerial) << std::hex << "margin " << margin << ": budget 0x" << got.budget;
    }
    if (margin == 0.0) {
      EXPECT_GE(selections, 1500);
    }
    if (margin == 2e-3) {
      EXPECT_GT(selections, 20);
      EXPECT_LT(selections, 750);  // the bound, not every step, decides
    }
    if (margin < 1.0) {
      EXPECT_GT(fewest, 0) << "the near slots left no slot out";
    } else {
      EXPECT_EQ(fewest, -1) << "an infinite margin left a slot out";
    }
  }
}

template <class V>
auto copy_of(const V& v) {
  auto h = Kokkos::create_mirror(Kokkos::HostSpace(), v);  // a copy, also of a host View
  Kokkos::deep_copy(h, v);
  return h;
}

// The two shapes on one sheared state (same list, same springs): every pair term is the same
// arithmetic, so the springs and the owners' instant tallies agree bitwise; the forces are the
// same terms added in another order, and so are the cumulative tallies (gather: per owner; newton:
// per stripe, at its first particle), so they agree to rounding.
TEST(Golden, NewtonAndGatherGiveTheSameForces) {
  if (!kNewtonHere) GTEST_SKIP() << kNoNewton;
  const Params p = test::deck(
      "[system]\nn_particles = 2000\nphi = 0.84\nrelax_steps = 600\nseed = 3\n[shear]\nrate = 2.5e-3\n"
      "[run]\ndt = 0.02\nreorder_every = 0\n");
  Simulation<Exec> sim(p);
  sim.use_force_kernel(ForceKernel::gather);
  sim.host_plan().wanted = true;  // the list's shares and the host plan: both shapes
  sim.initialize();
  for (int s = 0; s < 300; ++s) sim.step();
  ASSERT_GE(sim.host_plan().stripes, 4);
  auto& sys = sim.system();
  auto& springs = sim.neighbors().springs;
  const auto rows0 = springs.rows();
  const auto sx0 = copy_of(rows0.x), sy0 = copy_of(rows0.y);
  const auto opt = ForceOptions::step(p.run.dt, p.shear.rate * p.run.dt, true, true);
  struct Result {
    decltype(copy_of(sys.fx)) fx, fy, tq;
    decltype(copy_of(rows0.x)) sx, sy;
    decltype(copy_of(sys.instant)) ins;
    Totals totals;
  };
  auto run = [&](ForceKernel k) {
    const auto in = springs.rows();
    Kokkos::deep_copy(in.x, sx0);
    Kokkos::deep_copy(in.y, sy0);
    clear_cumulative(sys);
    sim.forces(opt, k);
    const auto out = springs.rows();
    return Result{copy_of(sys.fx), copy_of(sys.fy),  copy_of(sys.torque),  copy_of(out.x),
                  copy_of(out.y),  copy_of(sys.instant), reduce_totals(sys)};
  };
  const Result g = run(ForceKernel::gather), nw = run(ForceKernel::newton);
  double fmax = 0, tmax = 0, worst_f = 0, worst_t = 0;
  for (int i = 0; i < sys.n; ++i) {
    fmax = std::max({fmax, std::abs(g.fx(i)), std::abs(g.fy(i))});
    tmax = std::max(tmax, std::abs(g.tq(i)));
    worst_f = std::max({worst_f, std::abs(g.fx(i) - nw.fx(i)), std::abs(g.fy(i) - nw.fy(i))});
    worst_t = std::max(worst_t, std::abs(g.tq(i) - nw.tq(i)));
    for (int c = 0; c < int(g.ins.extent(1)); ++c) ASSERT_EQ(g.ins(i, c), nw.ins(i, c)) << "particle " << i;
    for (int k = 0; k < int(g.sx.extent(1)); ++k) {
      ASSERT_EQ(g.sx(i, k), nw.sx(i, k));
      ASSERT_EQ(g.sy(i, k), nw.sy(i, k));
    }
  }
  ASSERT_GT(fmax, 0.0);
  EXPECT_LE(worst_f, 1e-13 * fmax);
  const double gc[] = {g.totals.work, g.totals.diss_n, g.totals.diss_t, g.totals.diss_s};
  const double nc[] = {nw.totals.work, nw.totals.diss_n, nw.totals.diss_t, nw.totals.diss_s};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NE(gc[k], 0.0) << "cumulative tally " << k;
    EXPECT_NEAR(nc[k], gc[k], 1e-12 * std::abs(gc[k])) << "cumulative tally " << k;
  }
  EXPECT_LE(worst_t, 1e-13 * tmax);
  RecordProperty("max_force_difference_over_max_force", std::to_string(worst_f / fmax));
}

// The integration's two shapes (kernels/integrate.hpp: one work item per particle, the device's;
// SIMD loops over chunks, the host's) are the same laws: bitwise the same state and maxima after
// kick_drift and kick, with and without the SLLOD term and rotation, across box crossings (the
// wrap) on a sheared state. (On a device only the per-particle shape exists: skipped.)
TEST(Golden, IntegrationShapesAgreeBitwise) {
  if (!host_integration<Exec>()) GTEST_SKIP() << "the chunked shape is the host's";
  const Params p = test::deck(
      "[system]\nn_particles = 2000\nphi = 0.84\nrelax_steps = 300\nseed = 5\n[shear]\nrate = 2.5e-3\n"
      "[run]\ndt = 0.02\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  for (int s = 0; s < 100; ++s) sim.step();
  auto& sys = sim.system();
  const System<Exec> start = [&] {
    System<Exec> c(sys.n);
    c.mass = sys.mass;
    copy_fields(c, sys, [](auto) { return true; });
    return c;
  }();
  long crossings = 0;
  for (const bool sllod : {false, true}) {
    for (const bool rotation : {true, false}) {
      IntegratorOptions opt;
      opt.dt = 40.0 * p.run.dt;  // (large moves: many particles cross the box's edges)
      opt.rate = p.shear.rate;
      opt.dgamma = opt.rate * opt.dt;
      opt.sllod = sllod;
      opt.rotation = rotation;
      Box box = sim.box();
      box.advance(opt.dgamma);
      auto run = [&](IntegrationShape shape, DriftMaxima& m) {
        copy_fields(sys, start, [](auto) { return true; });
        m = kick_drift(sys, box, opt, shape);
        kick(sys, opt, shape);
        return host_copy(sys);
      };
      DriftMaxima mp, mc;
      const HostSystem a = run(IntegrationShape::per_particle, mp), b = run(IntegrationShape::chunks, mc);
      const HostSystem s0 = host_copy(start);
      EXPECT_EQ(mp.dr2, mc.dr2);
      EXPECT_EQ(mp.step2, mc.step2);
      for (int i = 0; i < sys.n; ++i) {
        ASSERT_EQ(a.x(i), b.x(i)) << "particle " << i;
        ASSERT_EQ(a.y(i), b.y(i)) << "particle " << i;
        ASSERT_EQ(a.vx(i), b.vx(i)) << "particle " << i;
        ASSERT_EQ(a.vy(i), b.vy(i)) << "particle " << i;
        ASSERT_EQ(a.omega(i), b.omega(i)) << "particle " << i;
        ASSERT_EQ(a.drx(i), b.drx(i)) << "particle " << i;
        ASSERT_EQ(a.dry(i), b.dry(i)) << "particle " << i;
        for (int c = 0; c < int(a.cumulative.extent(1)); ++c) ASSERT_EQ(a.cumulative(i, c), b.cumulative(i, c));
        ASSERT_TRUE(a.x(i) >= 0.0 && a.x(i) < box.L && a.y(i) >= 0.0 && a.y(i) < box.L) << "particle " << i;
        if (std::abs(a.y(i) - s0.y(i)) > 0.5 * box.L || std::abs(a.x(i) - s0.x(i)) > 0.5 * box.L) ++crossings;
      }
    }
  }
  EXPECT_GT(crossings, 0) << "no particle crossed an edge: the wrap's selects were not exercised";
  RecordProperty("crossings", std::to_string(crossings));
}

// A list built for gather (no host pair plan) is refused by the newton kernel, not read past.
TEST(Golden, NewtonKernelRefusesAListWithoutSlots) {
  if (!kNewtonHere) GTEST_SKIP() << kNoNewton;
  const Params p = test::deck("[system]\nn_particles = 400\nphi = 0.84\nrelax_steps = 200\nseed = 7\n");
  Simulation<Exec> sim(p);
  sim.use_force_kernel(ForceKernel::gather);
  sim.initialize();
  ASSERT_TRUE(HostPairPlan<Exec>::stripes_in(sim.cells().nc));
  EXPECT_THROW(sim.forces(ForceOptions::forces_only(), ForceKernel::newton), std::logic_error);
}

// A box of fewer than 4 cell rows has no stripes: the newton kernel gathers, with share slots.
TEST(Golden, TinyBoxRunsTheGatherShape) {
  if (!kNewtonHere) GTEST_SKIP() << kNoNewton;
  const Params p = test::deck(
      "[system]\nn_particles = 24\nphi = 0.84\nrelax_steps = 200\nseed = 5\n[shear]\nrate = 2.5e-3\n"
      "[run]\ndt = 0.02\n");
  auto run = [&](ForceKernel k) {
    Simulation<Exec> sim(p);
    sim.use_force_kernel(k);
    sim.initialize();
    for (int s = 0; s < 300; ++s) sim.step(s % 50 == 0);
    EXPECT_EQ(sim.host_plan().stripes, 0);
    EXPECT_GT(sim.neighbors().pair_fx.extent(1), 0u);
    return digest(sim);
  };
  EXPECT_EQ(run(ForceKernel::newton), run(ForceKernel::gather));
}

}  // namespace
