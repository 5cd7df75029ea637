// The lattice bins of a map (anisotropy.hpp: half_plane_bins, cos4): which bins of E(k) the
// anisotropy fit sees, on which shell and at which angle. Host only.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spectrum/anisotropy.hpp"

namespace sheardem::spectrum {
namespace {

int round_half_away(double a) { return int(a >= 0 ? std::floor(a + 0.5) : -std::floor(-a + 0.5)); }

}  // namespace

double cos4(double a, double b) {
  const double a2 = a * a, b2 = b * b, r2 = a2 + b2;
  return r2 > 0 ? (a2 * a2 - 6.0 * a2 * b2 + b2 * b2) / (r2 * r2) : 0.0;
}

LatticeMap half_plane_bins(const std::vector<double>& E, const std::vector<int>& row_index,
                           const std::vector<int>& col_index, const std::vector<double>& row_shift) {
  const std::size_t nr = row_index.size(), nc = col_index.size();
  if (E.size() != nr * nc)
    throw std::invalid_argument(fmt::format("anisotropy: map of {} values for {} x {} bins", E.size(), nr, nc));
  if (!row_shift.empty() && row_shift.size() != nr)
    throw std::invalid_argument("anisotropy: row_shift must have one value per row");
  if (nr == 0 || nc == 0) throw std::invalid_argument("anisotropy: empty map");
  const int amax = *std::max_element(row_index.begin(), row_index.end());
  const int bmax = *std::max_element(col_index.begin(), col_index.end());
  const int bmin = *std::min_element(col_index.begin(), col_index.end());
  LatticeMap m;
  m.shells = std::min({amax, bmax, -bmin});
  for (std::size_t i = 0; i < nr; ++i)
    for (std::size_t j = 0; j < nc; ++j) {
      const int a = row_index[i], b = col_index[j];
      if (!(a > 0 || (a == 0 && b > 0))) continue;
      const int shell = round_half_away(std::sqrt(double(a * a + b * b)));
      if (shell < 1 || shell > m.shells) continue;
      LatticeBin bin;
      bin.nx = a;
      bin.ny = b + (row_shift.empty() ? 0.0 : row_shift[i]);
      bin.shell = shell;
      bin.n2 = a * a + b * b;
      bin.E = E[i * nc + j];
      bin.index = i * nc + j;
      m.bins.push_back(bin);
    }
  return m;
}

LatticeMap half_plane_bins(const std::vector<double>& E, int grid, const std::vector<double>& row_shift) {
  std::vector<int> idx(grid);
  for (int a = 0; a < grid; ++a) idx[a] = a - grid / 2;
  return half_plane_bins(E, idx, idx, row_shift);
}

}  // namespace sheardem::spectrum
