// What a time step asks of the host (the GPU's cost beyond its kernels, docs/performance.md
// section 5), counted with Kokkos' tool callbacks on the backend under test:
//   - deep copies between two different allocations (a host <-> device transfer on a GPU):
//     none in a step without a neighbour rebuild and without output;
//   - reductions (each returns its value to the host: on a GPU a transfer of a few bytes and a
//     wait for the device): at most one, the rebuild check's max |dr|^2 (kernels/integrate.hpp);
//   - fences: recorded (Kokkos 4 fences the reduction above; 3.4 does not report it).
// The step runs in the device's shape on every backend (gather forces; the host's newton shape
// has its own machinery, e.g. the near slots' selection copies), so on a host backend the code
// paths a GPU runs are the ones counted: a copy or reduction added to them fails here before it
// costs a GPU anything.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "support/fixtures.hpp"

namespace {
using namespace sheardem;

struct Traffic {
  std::int64_t copies = 0, reductions = 0, fences = 0;
};
Traffic traffic;

void on_copy(Kokkos::Tools::SpaceHandle, const char*, const void* dst, Kokkos::Tools::SpaceHandle, const char*,
             const void* src, std::uint64_t bytes) {
  if (dst != src && bytes > 0) ++traffic.copies;  // a host mirror of a host View is the View itself
}
void on_reduce(const char*, std::uint32_t, std::uint64_t*) { ++traffic.reductions; }
void on_fence(const char*, std::uint32_t, std::uint64_t*) { ++traffic.fences; }

TEST(DeviceTraffic, AStepWithoutRebuildOrOutputCopiesNothingAndReducesOnce) {
  const Params p = test::deck(
      "[system]\nn_particles = 2048\nphi = 0.84\nrelax_steps = 2000\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\n");
  Simulation<TEST_EXECSPACE> sim(p);
  sim.use_force_kernel(ForceKernel::gather);  // the device's shape, on every backend
  sim.initialize();
  for (int s = 0; s < 200; ++s) sim.step();  // past the first rebuilds
  namespace tools = Kokkos::Tools::Experimental;
  tools::set_begin_deep_copy_callback(on_copy);
  tools::set_begin_parallel_reduce_callback(on_reduce);
  tools::set_begin_fence_callback(on_fence);
  int quiet_steps = 0;
  Traffic worst, total;
  for (int s = 0; s < 400; ++s) {
    const auto rebuilds = sim.rebuilds();
    traffic = Traffic{};
    sim.step();
    if (sim.rebuilds() != rebuilds) continue;  // a rebuild sizes the list on the host: allowed
    ++quiet_steps;
    EXPECT_EQ(traffic.copies, 0) << "step " << s << ": a host <-> device copy in a step without rebuild or output";
    EXPECT_LE(traffic.reductions, 1) << "step " << s << ": more than the rebuild check's one reduction";
    worst.copies = std::max(worst.copies, traffic.copies);
    worst.reductions = std::max(worst.reductions, traffic.reductions);
    worst.fences = std::max(worst.fences, traffic.fences);
    total.reductions += traffic.reductions;
    total.fences += traffic.fences;
  }
  tools::set_begin_deep_copy_callback(nullptr);
  tools::set_begin_parallel_reduce_callback(nullptr);
  tools::set_begin_fence_callback(nullptr);
  ASSERT_GT(quiet_steps, 300) << "too few steps without a rebuild to say anything";
  EXPECT_EQ(total.reductions, quiet_steps) << "the rebuild check reduces once per step";
  RecordProperty("quiet_steps", quiet_steps);
  RecordProperty("copies_per_step", std::to_string(worst.copies));
  RecordProperty("reductions_per_step", std::to_string(double(total.reductions) / quiet_steps));
  RecordProperty("fences_per_step", std::to_string(double(total.fences) / quiet_steps));
}

}  // namespace
