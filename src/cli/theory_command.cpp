// `sheardem theory`: placeholder until the theory stage lands.
#include <cstdio>

#include "cli/commands.hpp"

namespace sheardem::cli {

Command add_theory_command(CLI::App& parent) {
  Command c;
  c.app = parent.add_subcommand("theory", "the theory stage (not yet available)");
  c.app->allow_extras();
  c.run = [] {
    std::fprintf(stderr, "sheardem theory: this stage is not implemented yet\n");
    return 2;
  };
  return c;
}

}  // namespace sheardem::cli
