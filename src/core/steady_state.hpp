// Steady-state statistics of a time series: the averaging window and block means (host only, no
// Kokkos: the run summary and the theory stage both use them, so neither depends on the other).
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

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

struct MeanError {
  double mean = 0, error = 0;
};

// Mean over the window and its standard error from `blocks` consecutive block means (rows in a
// block are correlated, blocks much less so).
inline MeanError block_mean(const std::vector<double>& v, const Window& w, int blocks = 10) {
  MeanError r;
  if (w.count == 0) return r;
  double sum = 0;
  for (std::size_t i = w.first; i < w.first + w.count; ++i) sum += v[i];
  r.mean = sum / double(w.count);
  const std::size_t per = w.count / std::size_t(blocks);
  if (per == 0) return r;
  double s2 = 0;
  for (int b = 0; b < blocks; ++b) {
    double m = 0;
    for (std::size_t i = 0; i < per; ++i) m += v[w.first + std::size_t(b) * per + i];
    m /= double(per);
    s2 += (m - r.mean) * (m - r.mean);
  }
  r.error = std::sqrt(s2 / double(blocks - 1) / double(blocks));
  return r;
}

}  // namespace sheardem
