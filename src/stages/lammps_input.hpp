// The LAMMPS peer of a sheardem deck: an input script for Debian's lmp (GRANULAR package) with the
// same N, phi, diameters, masses, contact law, time step and shear rate (docs/lammps.md).
#pragma once
#include <cstdint>
#include <string>

#include "deck/params.hpp"

namespace sheardem {

struct LammpsRun {
  std::int64_t warm_steps = 1000;     // shear steps before the measured run
  std::int64_t measured_steps = 2000; // the run whose "Loop time" is the peer's speed
  std::int64_t thermo_every = 0;      // 0: once per strain 0.01 (or the measured steps)
};

// The script's text. Relaxation is LAMMPS' own (soft potential + FIRE); the shear run starts
// on the affine profile, as sheardem's does.
std::string lammps_input(const Params& p, const LammpsRun& r);

}  // namespace sheardem
