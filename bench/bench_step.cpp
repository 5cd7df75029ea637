// The levers of the time step, each timed alone (Google Benchmark; docs/performance.md):
//   BM_Forces/<kernel>/<tallies>/N   compute_forces on a warmed sheared state (quick deck's scene)
//   BM_Step/N                        one whole step (kick, drift, forces, kick)
//   BM_Triad/bytes                   a STREAM-like triad a = b + s c on Views: the bandwidth roof
// Build with -DSHEARDEM_ENABLE_BENCHMARK=ON; run e.g.
//   OMP_NUM_THREADS=1 build/openmp/bench/bench_step --benchmark_filter=Forces
// The CPU time column is the one to read on a shared machine (it excludes waiting).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "deck/deck.hpp"
#include "stages/simulation.hpp"

namespace {
using namespace sheardem;
using Exec = Kokkos::DefaultHostExecutionSpace;

// One warmed simulation per N, shared by the benchmarks (relaxation and warm-up are slow);
// cleared before Kokkos finalizes.
std::map<int, std::unique_ptr<Simulation<Exec>>> sims;

Simulation<Exec>& scene(int n) {
  auto& s = sims[n];
  if (!s) {
    Params p = parse_deck("[system]\nn_particles = " + std::to_string(n) +
                              "\nphi = 0.84\n[shear]\nrate = 2.5e-3\n[run]\ndt = 4e-3\n",
                          "<bench deck>");
    s = std::make_unique<Simulation<Exec>>(p);
    s->initialize();
    for (int k = 0; k < 300; ++k) s->step();
  }
  return *s;
}

void BM_Forces(benchmark::State& state) {
  const auto kernel = state.range(0) == 0 ? ForceKernel::gather : ForceKernel::newton;
  const bool budget = state.range(1) != 0;
  auto& sim = scene(int(state.range(2)));
  sim.use_force_kernel(kernel);
  const auto& p = sim.params();
  const auto opt = ForceOptions::step(p.run.dt, p.shear.rate * p.run.dt, budget, false);
  for (auto _ : state) {
    sim.forces(opt, kernel);
    Exec().fence();
  }
  state.counters["ns/particle"] =
      benchmark::Counter(double(sim.system().n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(kernel == ForceKernel::gather ? "gather" : "newton") + (budget ? "+budget" : ""));
}
BENCHMARK(BM_Forces)->ArgsProduct({{0, 1}, {0, 1}, {2048, 8192, 32768}})->Unit(benchmark::kMicrosecond);

void BM_Step(benchmark::State& state) {
  auto& sim = scene(int(state.range(0)));
  sim.use_force_kernel(default_force_kernel<Exec>());
  for (auto _ : state) {
    sim.step();
    Exec().fence();
  }
  state.counters["ns/particle"] =
      benchmark::Counter(double(sim.system().n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Step)->Arg(8192)->Arg(32768)->Unit(benchmark::kMicrosecond);

// a = b + s c over n doubles: 24 bytes per element moved (STREAM counts 3 x 8)
void BM_Triad(benchmark::State& state) {
  const int n = int(state.range(0) / 24);
  Kokkos::View<double*, Exec::memory_space> a("a", n), b("b", n), c("c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  const double s = 3.0;
  for (auto _ : state) {
    Kokkos::parallel_for(
        "triad", Kokkos::RangePolicy<Exec>(0, n), KOKKOS_LAMBDA(const int i) { a(i) = b(i) + s * c(i); });
    Exec().fence();
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(n) * 24);
}
BENCHMARK(BM_Triad)->Arg(1 << 20)->Arg(1 << 23)->Arg(1 << 28)->UseRealTime()->Unit(benchmark::kMicrosecond);

// What one parallel region costs: a kernel over n = 1 (the fork/join alone) or 8192 doubles
// (the quick scene's N); the step launches three (kick_drift, the newton forces, kick).
void BM_ForkJoin(benchmark::State& state) {
  const int n = int(state.range(0));
  Kokkos::View<double*, Exec::memory_space> a("a", n);
  for (auto _ : state) {
    Kokkos::parallel_for(
        "fork_join", Kokkos::RangePolicy<Exec>(0, n), KOKKOS_LAMBDA(const int i) { a(i) += 1.0; });
    Exec().fence();
  }
}
BENCHMARK(BM_ForkJoin)->Arg(1)->Arg(8192)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard kokkos(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  sims.clear();
  return 0;
}
