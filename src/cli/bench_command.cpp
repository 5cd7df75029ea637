// `sheardem bench`: placeholder, being written.
#include "cli/commands.hpp"

namespace sheardem::cli {

Command add_bench_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("bench", "(not yet available)");
  return Command{app, [] { return 1; }};
}

}  // namespace sheardem::cli
