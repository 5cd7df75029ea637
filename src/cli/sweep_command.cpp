// `sheardem sweep`: placeholder, being written.
#include "cli/commands.hpp"

namespace sheardem::cli {

Command add_sweep_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("sweep", "(not yet available)");
  return Command{app, [] { return 1; }};
}

}  // namespace sheardem::cli
