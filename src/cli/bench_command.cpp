// `sheardem bench [DECK] [--n 2048,8192] [--warm K] [--steps K] [--set k=v]... [--json F]
//                 [--lammps-input DIR] [--force-kernel gather|newton] [--no-spectrum] [--no-output]`
// Speed of the sheared scene of a deck (default inputs/quick.toml's scene): see src/stages/bench.hpp.
#include <fmt/format.h>

#include <iterator>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "deck/deck.hpp"
#include "stages/bench.hpp"
#include "kernels/force_options.hpp"

namespace sheardem::cli {

Command add_bench_command(CLI::App& parent) {
  auto* app = parent.add_subcommand("bench", "particle-steps per second of a deck's sheared scene, by stage and N");
  struct State {
    std::string deck = "inputs/quick.toml";
    std::vector<std::string> overrides;
    std::vector<std::int64_t> sizes{2048, 8192, 32768};
    BenchOptions opt;
    bool no_spectrum = false, no_output = false;
  };
  auto st = std::make_shared<State>();
  app->add_option("deck", st->deck, "input deck whose scene is timed (N is replaced by --n)")->capture_default_str();
  app->add_option("--n", st->sizes, "particle numbers, comma-separated (even, >= 16)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t(16), std::int64_t(1) << 31));
  app->add_option("--warm", st->opt.warm, "shear steps after the relaxation, before timing")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t(0), std::int64_t(1) << 40));
  app->add_option("--steps", st->opt.steps, "timed steps (repeated once with stage timers)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t(1), std::int64_t(1) << 40));
  app->add_option("--set", st->overrides, "override a deck value: section.key=value (repeatable)");
  app->add_option("--json", st->opt.json, "write the results as JSON to this file");
  app->add_option("--lammps-input", st->opt.lammps_dir, "write the LAMMPS peer input in.N<N>.lmp per N to this folder");
  app->add_option("--force-kernel", st->opt.force_kernel,
                  "force kernel shape: gather (GPU shape) or newton (host); default: the backend's")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(sheardem::kForceKernelNames), std::end(sheardem::kForceKernelNames))));
  app->add_flag("--no-spectrum", st->no_spectrum, "do not time spectrum samples");
  app->add_flag("--no-output", st->no_output, "do not time snapshot and checkpoint writes");
  Command c;
  c.app = app;
  c.run = [st] {
    st->opt.sizes = st->sizes;
    st->opt.spectrum = !st->no_spectrum;
    st->opt.output = !st->no_output;
    for (auto n : st->sizes)
      if (n % 2 != 0)
        throw DeckError(fmt::format("bench --n: {} is odd; N must be even (half small, half large disks)", n), "");
    return run_bench(st->deck, st->overrides, st->opt);
  };
  return c;
}

}  // namespace sheardem::cli
