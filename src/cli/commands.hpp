// Subcommands of the sheardem executable beyond run/check: each stage registers its own in its own
// file (src/cli/<stage>_command.cpp), so stages never edit main.cpp.
#pragma once
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>

namespace sheardem::cli {

struct Command {
  CLI::App* app = nullptr;   // the subcommand, to test whether it was chosen
  std::function<int()> run;  // called with Kokkos initialised; returns the exit status
  // Optional, called before Kokkos starts (MPI_Init, this rank's device); the handle it returns is
  // released after Kokkos has finalised (MPI_Finalize).
  std::function<std::shared_ptr<void>()> before_kokkos;
};

Command add_spectrum_command(CLI::App& parent);  // src/cli/spectrum_command.cpp
Command add_theory_command(CLI::App& parent);    // src/cli/theory_command.cpp
Command add_sweep_command(CLI::App& parent);     // src/cli/sweep_command.cpp
Command add_bench_command(CLI::App& parent);     // src/cli/bench_command.cpp
Command add_anisotropy_command(CLI::App& parent);  // src/cli/anisotropy_command.cpp
Command add_summary_command(CLI::App& parent);   // src/cli/summary_command.cpp

}  // namespace sheardem::cli
