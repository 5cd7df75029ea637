#include "system/initial.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace sheardem {

HostSystem random_configuration(std::int64_t n, double d_small, double d_large, double L, Rng& rng) {
  HostSystem p{int(n)};  // zeroed
  // rejection grid: cells no smaller than the largest exclusion distance 0.25 * d_large
  const double excl_max = 0.25 * d_large;
  const int nc = std::max(1, int(L / excl_max));
  const double cs = L / nc;
  std::vector<std::vector<std::int64_t>> grid(std::size_t(nc) * nc);
  for (std::int64_t i = 0; i < n; ++i) {
    p.id[i] = std::uint64_t(i);
    p.species[i] = i < n / 2 ? 0 : 1;
    p.diameter[i] = p.species[i] == 0 ? d_small : d_large;
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double x = rng.uniform() * L, y = rng.uniform() * L;
      const int cx = std::min(nc - 1, int(x / cs)), cy = std::min(nc - 1, int(y / cs));
      bool ok = true;
      for (int oy = -1; oy <= 1 && ok; ++oy) {
        for (int ox = -1; ox <= 1 && ok; ++ox) {
          const int gx = (cx + ox + nc) % nc, gy = (cy + oy + nc) % nc;
          for (std::int64_t j : grid[std::size_t(gy) * nc + gx]) {
            double dx = x - p.x[j], dy = y - p.y[j];
            dx -= L * std::floor(dx / L + 0.5);  // no shear yet: plain periodic image
            dy -= L * std::floor(dy / L + 0.5);
            const double excl = 0.25 * 0.5 * (p.diameter[i] + p.diameter[j]);
            if (dx * dx + dy * dy < excl * excl) {
              ok = false;
              break;
            }
          }
        }
      }
      if (ok) {
        p.x[i] = x;
        p.y[i] = y;
        grid[std::size_t(cy) * nc + cx].push_back(i);
        placed = true;
      }
    }
    if (!placed) throw std::runtime_error("random_configuration: could not place particle " + std::to_string(i));
  }
  return p;
}

}  // namespace sheardem
