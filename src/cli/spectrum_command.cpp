// `sheardem spectrum`: placeholder until the spectrum stage lands.
#include <cstdio>

#include "cli/commands.hpp"

namespace sheardem::cli {

Command add_spectrum_command(CLI::App& parent) {
  Command c;
  c.app = parent.add_subcommand("spectrum", "the spectrum stage (not yet available)");
  c.app->allow_extras();
  c.run = [] {
    std::fprintf(stderr, "sheardem spectrum: this stage is not implemented yet\n");
    return 2;
  };
  return c;
}

}  // namespace sheardem::cli
