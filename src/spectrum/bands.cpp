// The anisotropy by band of wave number and the anisotropy length (anisotropy.hpp: standard_bands,
// band_index, anisotropy_half_k; docs/spectrum.md, "Bands"), on a fit of anisotropy.cpp. Host only.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spectrum/anisotropy.hpp"

namespace sheardem::spectrum {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::vector<Band> standard_bands(double e0, double e1, double dk, int shells) {
  if (!(std::isfinite(e0) && std::isfinite(e1) && e0 > 0 && e1 > e0))
    throw std::invalid_argument(
        fmt::format("band edges [{}, {}]: allowed 0 < e0 < e1 (k d_m; finite)", e0, e1));
  if (!(dk > 0)) throw std::invalid_argument("bands: the shell spacing dk must be > 0");
  // the shells j with lo <= j dk < hi (a relative 1e-9 so that an edge on a shell counts it above)
  auto range = [&](const char* name, double lo, double hi) {
    Band b;
    b.name = name;
    b.k_min = lo;
    b.k_max = hi;
    b.first = std::max(1, int(std::ceil(lo / dk * (1 - 1e-9))));
    b.last = std::isfinite(hi) ? int(std::ceil(hi / dk * (1 - 1e-9))) - 1 : shells;
    b.last = std::min(b.last, shells);
    return b;
  };
  Band box;
  box.name = "box";
  box.k_min = dk;
  box.k_max = 2 * dk;
  box.first = 1;
  box.last = std::min(2, shells);
  return {box, range("large", 0.0, e0), range("meso", e0, e1),
          range("grain", e1, std::numeric_limits<double>::infinity())};
}

Index band_index(const AnisotropyFit& f, const Band& b) {
  return b.empty() ? Index{kNaN, kNaN} : shell_range_index(f, b.first, b.last);
}

double anisotropy_half_k(const AnisotropyFit& f, const Band& large, double dk) {
  const double A_large = band_index(f, large).A;
  if (!(A_large > 0) || large.empty()) return kNaN;
  const int J = f.shells;
  auto smoothed = [&](int j) {
    const int w = std::max(1, int(0.3 * j));
    return shell_range_index(f, j - w, j + w).A;
  };
  // the last shell at or above half: A(k) stays below half beyond it (noisy box shells below it,
  // e.g. a negative shell 1, do not move it)
  const double half = 0.5 * A_large;
  int last = 0;
  for (int j = large.first; j <= J; ++j)
    if (smoothed(j) >= half) last = j;
  if (last == 0 || last == J) return kNaN;  // never at half, or never below it within the map
  const double a = smoothed(last), b = smoothed(last + 1);
  return (last + (a - half) / (a - b)) * dk;  // linear in k between shells last and last + 1
}

}  // namespace sheardem::spectrum
