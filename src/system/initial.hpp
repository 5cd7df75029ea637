// Initial configuration: N/2 small and N/2 large disks at uniformly random positions in the box,
// drawn on the host with sheardem's own generator (same on every backend). A position closer
// than 0.25 (r_i + r_j) to an earlier centre is redrawn, so no two centres coincide and every
// contact normal is defined; the large overlaps left are removed by the relaxation of the
// simulation stage (steepest descent on the normal spring energy).
#pragma once
#include <cstdint>

#include "core/rng.hpp"
#include "deck/params.hpp"
#include "system/system.hpp"

namespace sheardem {

// The host System once held as a struct of vectors; the name stays for the tests that use it.
using HostParticles = HostSystem;

// Every field zero but id, species, diameter and the positions.
HostSystem random_configuration(std::int64_t n, double d_small, double d_large, double L, Rng& rng);

}  // namespace sheardem
