// `sheardem run`: the simulation stage with its output (time series, snapshots, checkpoints,
// progress, summary), on the backend the deck asks for.
#pragma once
#include <string>

#include "deck/params.hpp"

namespace sheardem {

struct RunOptions {
  std::string out_dir;  // overrides output.dir when not empty
  bool restart = false; // continue from <out>/checkpoint.h5
  bool quiet = false;   // no progress line
  // "gather" (the GPU's shape) or "newton" (the host's) instead of the backend's force kernel
  // (kernels/forces.hpp): `sheardem run --force-kernel gather` on a host backend gives the
  // trajectory a GPU should reproduce bit for bit (scripts/gpu-check). "": the backend's.
  std::string force_kernel;
  // Tests only (no command-line flag): after this step, return at once as a kill -9 would leave
  // the folder -- no final outputs, no run.complete; run_simulation then returns 137. < 0: off.
  std::int64_t abandon_after_step = -1;
  // Tests only: at this checkpoint step, return 137 after the time series is written and before
  // the checkpoint is (the worst moment for a kill). < 0: off.
  std::int64_t abandon_mid_checkpoint_at_step = -1;
};

// Returns the process exit status (0 ok). Throws DeckError / io::FileError / SimulationError /
// runtime_error.
int run_simulation(const Params& p, const std::string& resolved_deck, const RunOptions& opt);

// One line per fact: execution space, threads, Kokkos version, precision, build type.
std::string build_banner(const std::string& backend);

}  // namespace sheardem
