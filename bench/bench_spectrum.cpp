// Speed against error of the spectrum transforms (issue 4): N = 2048, 32768, 131072 random
// particles at phi-like density, a 256 x 256 lab k-grid (257^2 modes) at a non-integer strain.
//   fast/N/digits : the NUFFT at tolerance 10^-digits, time per sample; counter rel_error is the
//                   relative l2 error against the direct sum on a fixed subset of modes
//   exact/N       : the direct sum on `subset` modes, timed; counter full_s is that time scaled
//                   to all 257^2 modes (the full sum at N = 131072 is ~8.7e9 terms)
// Run: bench_spectrum --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "spectrum/spectrum.hpp"

namespace {
using namespace sheardem::spectrum;
using Exec = Kokkos::DefaultExecutionSpace;
using DView = Kokkos::View<double*, Exec::memory_space>;
using IView = Kokkos::View<int*, Exec::memory_space>;
constexpr int kGrid = 256;
constexpr int kSubset = 2048;

struct Data {
  int n = 0;
  double L = 0, offset = 0;
  DView x, y, vx, vy;
};

Data make_data(int n) {
  Data d;
  d.n = n;
  d.L = std::sqrt(n / 0.84 * 0.785);  // area fraction ~0.84 for mean diameter 1
  d.offset = 0.3713 * d.L;
  d.x = DView("x", n);
  d.y = DView("y", n);
  d.vx = DView("vx", n);
  d.vy = DView("vy", n);
  auto hx = Kokkos::create_mirror_view(d.x), hy = Kokkos::create_mirror_view(d.y);
  auto hvx = Kokkos::create_mirror_view(d.vx), hvy = Kokkos::create_mirror_view(d.vy);
  std::mt19937_64 g(12345);
  std::uniform_real_distribution<double> U(0, d.L);
  std::normal_distribution<double> N(0, 1);
  for (int i = 0; i < n; ++i) {
    hx(i) = U(g);
    hy(i) = U(g);
    hvx(i) = N(g);
    hvy(i) = N(g);
  }
  Kokkos::deep_copy(d.x, hx);
  Kokkos::deep_copy(d.y, hy);
  Kokkos::deep_copy(d.vx, hvx);
  Kokkos::deep_copy(d.vy, hvy);
  return d;
}

std::vector<std::pair<int, Data>>& data_cache() {
  static std::vector<std::pair<int, Data>> cache;
  return cache;
}

const Data& data(int n) {
  auto& cache = data_cache();
  for (auto& c : cache)
    if (c.first == n) return c.second;
  cache.emplace_back(n, make_data(n));
  return cache.back().second;
}

// The subset: every (total / kSubset)-th mode of the layout, direct sum on it.
struct Reference {
  std::vector<int> index;
  std::vector<std::complex<double>> F;
};

void subset_modes(const ModeLayout& l, std::vector<int>& which, IView& mx, IView& my) {
  const int total = l.modes(), side = 2 * l.K + 1;
  which.resize(kSubset);
  mx = IView("mx", kSubset);
  my = IView("my", kSubset);
  auto hx = Kokkos::create_mirror_view(mx), hy = Kokkos::create_mirror_view(my);
  for (int m = 0; m < kSubset; ++m) {
    const int idx = int((long(m) * total) / kSubset);
    which[m] = idx;
    const int a = idx / side - l.K, b = idx % side - l.K;
    hx(m) = a;
    hy(m) = b + l.shift[a + l.K];
  }
  Kokkos::deep_copy(mx, hx);
  Kokkos::deep_copy(my, hy);
}

double exact_subset(const Data& d, const ModeLayout& l, Reference& r) {
  DView u("u", d.n), v("v", d.n), out("out", 2 * kSubset);
  IView mx, my;
  subset_modes(l, r.index, mx, my);
  Kokkos::Timer t;
  sheared_coordinates<Exec>(d.x, d.y, d.n, d.L, l.shear, u, v);
  direct_sum<Exec>(u, v, d.vx, d.vy, d.n, mx, my, kSubset, out);
  Kokkos::fence();
  const double s = t.seconds();
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  r.F.resize(kSubset);
  for (int m = 0; m < kSubset; ++m) r.F[m] = {h(2 * m), h(2 * m + 1)};
  return s;
}

std::vector<std::pair<int, Reference>>& reference_cache() {
  static std::vector<std::pair<int, Reference>> cache;
  return cache;
}

const Reference& reference(int n) {
  auto& cache = reference_cache();
  for (auto& c : cache)
    if (c.first == n) return c.second;
  const Data& d = data(n);
  Reference r;
  exact_subset(d, mode_layout(kGrid, d.offset, d.L), r);
  cache.emplace_back(n, std::move(r));
  return cache.back().second;
}

void fast(benchmark::State& state) {
  const int n = int(state.range(0));
  const double tol = std::pow(10.0, -double(state.range(1)));
  const Data& d = data(n);
  Options o;
  o.grid = kGrid;
  o.tolerance = tol;
  o.check_modes = 0;
  Transform<Exec> t(n, d.L, o);
  const ModeLayout l = mode_layout(kGrid, d.offset, d.L);
  std::vector<std::complex<double>> F;
  for (auto _ : state) {
    t.compute(d.x, d.y, d.vx, d.vy, l, F);
    benchmark::DoNotOptimize(F.data());
  }
  const Reference& r = reference(n);
  double num = 0, den = 0;
  for (int m = 0; m < kSubset; ++m) {
    num += std::norm(F[r.index[m]] - r.F[m]);
    den += std::norm(r.F[m]);
  }
  state.counters["tol"] = tol;
  state.counters["rel_error"] = std::sqrt(num / den);
  state.counters["width"] = t.kernel().width;
  state.counters["fine_nx"] = t.fine_nx();
  state.counters["fine_ny"] = t.fine_ny();
}

void exact(benchmark::State& state) {
  const int n = int(state.range(0));
  const Data& d = data(n);
  const ModeLayout l = mode_layout(kGrid, d.offset, d.L);
  double s = 0;
  int it = 0;
  for (auto _ : state) {
    Reference r;
    s += exact_subset(d, l, r);
    ++it;
  }
  state.counters["subset"] = kSubset;
  state.counters["full_s"] = s / it * double(l.modes()) / kSubset;
}

BENCHMARK(fast)
    ->ArgsProduct({{2048, 32768, 131072}, {4, 8, 12}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(exact)->Args({2048})->Args({32768})->Args({131072})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard guard(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  data_cache().clear();  // Views go before Kokkos::finalize
  reference_cache().clear();
  return 0;
}
