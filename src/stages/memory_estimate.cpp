#include "stages/memory_estimate.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include "deck/deck.hpp"

namespace sheardem {
namespace {
std::string mib(double bytes) { return fmt::format("{:.0f} MiB", bytes / double(1 << 20)); }
}  // namespace

std::string MemoryEstimate::text() const {
  return fmt::format("about {} (particles {}, in-situ spectrum {}, fixed {})", mib(total()), mib(particles),
                     mib(spectrum), mib(fixed));
}

MemoryEstimate estimate_run_memory(const Params& p) {
  MemoryEstimate e;
  e.particles = kBytesPerParticle * double(p.system.n_particles);
  if (p.spectrum.enabled) e.spectrum = kBytesPerGridPoint * double(p.spectrum.grid) * double(p.spectrum.grid);
  return e;
}

double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

void refuse_if_too_big(const Params& p, double limit_bytes, const std::string& limit_source) {
  const double limit = limit_bytes > 0 ? limit_bytes : machine_memory_bytes();
  const MemoryEstimate e = estimate_run_memory(p);
  if (limit <= 0 || e.total() <= limit) return;
  const bool spectrum = e.spectrum > e.particles;
  const std::string key = spectrum ? "spectrum.grid" : "system.n_particles";
  const double fit = spectrum ? 0 : (limit - e.fixed - e.spectrum) / kBytesPerParticle;
  throw DeckError(
      fmt::format("{}: {} = {}: the run needs {}, more than the {} of {}; allowed: {}", p.source, key,
                  spectrum ? p.spectrum.grid : p.system.n_particles, e.text(), mib(limit), limit_source,
                  spectrum   ? std::string("a smaller spectrum.grid or spectrum.k_max")
                  : fit >= 2 ? fmt::format("n_particles <= about {:.3g} here, or a machine with more memory", fit)
                             : fmt::format("a limit above the fixed {} and the spectrum's {}", mib(e.fixed), mib(e.spectrum))),
      key);
}

}  // namespace sheardem
