// Steady-state statistics of a time series: the averaging window and its block means (host only, no
// Kokkos: the run summary and the theory stage both use them, so neither depends on the other; the
// estimator itself is core/stats.hpp's).
#pragma once
#include <cstddef>
#include <vector>

#include "core/stats.hpp"

namespace sheardem {

struct Window {
  std::size_t first = 0, count = 0;
  double lo = 0, hi = 0;
};

// The paper averages over 1 < strain < 2 of a run to strain 2: in general the second half of the
// run in strain (so a run to strain 2 uses [1, 2]).
inline Window steady_window(const std::vector<double>& strain) {
  Window w;
  if (strain.empty()) return w;
  w.hi = strain.back();
  w.lo = 0.5 * w.hi;
  while (w.first < strain.size() && strain[w.first] < w.lo) ++w.first;
  w.count = strain.size() - w.first;
  return w;
}

// Mean over the window and its standard error from `blocks` consecutive block means (stats.hpp).
inline MeanError block_mean(const std::vector<double>& v, const Window& w, int blocks = 10) {
  return block_mean(v, w.first, w.count, blocks);
}

}  // namespace sheardem
