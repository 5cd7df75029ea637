// What a run will allocate, estimated from its deck before anything is allocated (issue 26): a
// run that cannot fit is refused with exit 2 naming the key, instead of dying in an allocation.
// The constants are measured (maximum resident set of `sheardem run` on the smoke deck at
// N = 16384 and 131072, with and without a 512^2 in-situ spectrum, OpenMP build, 2026-12-22):
// 1162 bytes per particle, 16 MiB fixed, 43-54 bytes per spectrum grid point; rounded up below.
#pragma once
#include <string>

#include "deck/params.hpp"

namespace sheardem {

inline constexpr double kBytesPerParticle = 1300;   // fields, tallies, list and history rows, cells
inline constexpr double kBytesFixed = 24.0 * (1 << 20);
inline constexpr double kBytesPerGridPoint = 64;    // in-situ spectrum: grids, accumulators, blocks

struct MemoryEstimate {
  double particles = 0, spectrum = 0, fixed = kBytesFixed;
  double total() const { return particles + spectrum + fixed; }
  std::string text() const;  // "about 171 MiB (particles 162 MiB, in-situ spectrum 16 MiB, fixed 24 MiB)"
};

MemoryEstimate estimate_run_memory(const Params& p);

// The machine's physical memory in bytes (0 when unknown).
double machine_memory_bytes();

// DeckError (exit 2) naming system.n_particles (or spectrum.grid, when that is the larger part)
// when the estimate exceeds `limit_bytes` (<= 0: the machine's memory).
void refuse_if_too_big(const Params& p, double limit_bytes, const std::string& limit_source);

}  // namespace sheardem
