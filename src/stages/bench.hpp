// `sheardem bench`: particle-steps per second of the sheared scene of a deck for several N, the
// time split by stage, memory per particle, spectrum-sample and output times, and the slope of
// cost against N (docs/performance.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/stage_clock.hpp"

namespace sheardem {

struct BenchOptions {
  std::vector<std::int64_t> sizes;  // N values (system.n_particles overrides)
  std::int64_t warm = 1000;         // shear steps before timing (after the relaxation)
  std::int64_t steps = 2000;        // timed steps (then as many again with stage timers)
  bool spectrum = true;             // time spectrum samples with the deck's [spectrum] options
  bool output = true;               // time a snapshot and a checkpoint write
  std::string json;                 // write the rows here as JSON (optional)
  std::string lammps_dir;           // write the LAMMPS peer input for each N here (optional)
  std::string force_kernel;         // "gather" or "newton" (kernels/forces.hpp); empty: the backend's
  bool quiet = false;
};

struct BenchRow {
  std::int64_t n = 0, steps = 0, rebuilds = 0;
  std::string backend;
  int threads = 1;
  double seconds = 0;                 // timed steps, no stage timers
  double particle_steps_per_s = 0;
  StageTimes stages;                  // the same number of steps again, fenced per stage
  double neighbors_per_particle = 0;  // full-list slots / N
  double near_per_particle = -1;      // the newton kernel's near owner slots / N (-1: not that kernel)
  std::int64_t near_selections = 0;   // near-slot selections in the timed steps
  double contacts_per_particle = 0;   // Z = 2 contacts / N
  double bytes_per_particle = 0;      // every sheardem View alive in the run's memory space / N (LiveViews)
  double spectrum_ms = -1;            // per sample (-1: not timed)
  double snapshot_ms = -1, checkpoint_ms = -1;
};

// Runs every size; prints a table (and writes opt.json / opt.lammps_dir). Exit status.
int run_bench(const std::string& deck_path, const std::vector<std::string>& overrides, const BenchOptions& opt);

}  // namespace sheardem
