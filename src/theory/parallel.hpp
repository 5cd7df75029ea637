// Host threads over independent k points of the theory stage (each point is a few 4x4 dense
// problems; Eigen on the host). Threads: OMP_NUM_THREADS if set, else the hardware's count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace sheardem::theory {

inline unsigned theory_threads() {
  if (const char* s = std::getenv("OMP_NUM_THREADS")) {
    const int n = std::atoi(s);
    if (n > 0) return static_cast<unsigned>(n);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

// f(i) for i = 0..n-1, dynamically shared among the threads; f must not throw.
template <class F>
void parallel_for(std::size_t n, F&& f) {
  const unsigned t = static_cast<unsigned>(std::min<std::size_t>(theory_threads(), n));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

}  // namespace sheardem::theory
