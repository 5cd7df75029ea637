// sheardem: one executable, subcommands per stage.
//   sheardem run DECK [--set section.key=value ...] [--out DIR] [--restart] [--quiet] [--force-kernel K]
//   sheardem check DECK [--set ...]      validate and print the resolved deck
//   sheardem spectrum|theory|sweep|bench|anisotropy|summary ...   (registered by their stages, src/cli/commands.hpp)
//   sheardem --version
// Exit status: 0 ok, 2 bad input (deck or command line), 3 the simulation stopped, 1 other errors.
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/guarded.hpp"
#include "kernels/force_options.hpp"
#include "deck/deck.hpp"
#include "sheardem/config.hpp"
#include "stages/memory_estimate.hpp"
#include "stages/run.hpp"
#include "sweep/sweep.hpp"

using sheardem::cli::guarded;  // exit statuses: cli/guarded.hpp

int main(int argc, char** argv) {
  CLI::App app{"sheardem: 2D frictional disks under Lees-Edwards shear, and their nonaffine spectra"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sheardem ") + SHEARDEM_VERSION + " (Kokkos " +
                                        std::to_string(KOKKOS_VERSION) + ", " + SHEARDEM_BUILD_TYPE + ")");
  std::string deck_path, out_dir;
  std::vector<std::string> overrides;
  bool restart = false, quiet = false;
  double max_memory_gib = 0;  // 0: the machine's physical memory

  auto* run = app.add_subcommand("run", "run the simulation of a deck");
  run->add_option("deck", deck_path, "input deck (TOML), e.g. inputs/quick.toml")->required();
  run->add_option("--set", overrides, "override a deck value: section.key=value (repeatable)");
  run->add_option("--out", out_dir, "output directory (default: output.dir of the deck)");
  run->add_flag("--restart", restart, "continue from <out>/checkpoint.h5");
  run->add_flag("--quiet", quiet, "no progress line on stderr");
  std::string force_kernel;
  run->add_option("--force-kernel", force_kernel,
                  "force kernel shape: gather (the GPU's, bit for bit on any backend) or newton (host); "
                  "default: the backend's")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(sheardem::kForceKernelNames), std::end(sheardem::kForceKernelNames))));
  const auto memory_option = [&](CLI::App* c) {
    c->add_option("--max-memory", max_memory_gib, "refuse a run whose memory estimate exceeds this many GiB "
                                                  "(default: the machine's memory)")
        ->check(CLI::Range(1e-3, 1e6));
  };
  memory_option(run);

  auto* check = app.add_subcommand("check", "validate a deck and print it fully resolved");
  check->add_option("deck", deck_path, "input deck (TOML)")->required();
  check->add_option("--set", overrides, "override a deck value: section.key=value (repeatable)");
  memory_option(check);

  const sheardem::cli::Command stages[] = {
      sheardem::cli::add_spectrum_command(app), sheardem::cli::add_theory_command(app),
      sheardem::cli::add_sweep_command(app), sheardem::cli::add_bench_command(app),
      sheardem::cli::add_anisotropy_command(app), sheardem::cli::add_summary_command(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  for (const auto& stage : stages) {
    if (!*stage.app) continue;
    std::shared_ptr<void> session;  // released after Kokkos (MPI_Finalize after Kokkos::finalize)
    const int rc = guarded([&] {
      if (stage.before_kokkos) session = stage.before_kokkos();
      return 0;
    });
    if (rc != 0) return rc;
    int status = 0;
    {
      Kokkos::ScopeGuard guard(argc, argv);
      status = guarded(stage.run);
    }
    session.reset();
    return status;
  }

  sheardem::Params params;
  const int rc = guarded([&] {
    if (*run) sheardem::sweep::refuse_sweep_deck(deck_path, overrides);  // its points: `sheardem sweep`
    params = sheardem::load_deck(deck_path, overrides);
    if (*run && run->count("--out") && out_dir.empty())
      throw sheardem::DeckError(deck_path + ": --out '': an empty output directory; allowed: a path (or no --out: "
                                "output.dir = \"" + params.output.dir + "\")", "output.dir");
    // before any allocation: a run that cannot fit is refused here (exit 2), not in Kokkos
    sheardem::refuse_if_too_big(params, max_memory_gib * double(1 << 30),
                                max_memory_gib > 0 ? "--max-memory" : "this machine's memory");
    return 0;
  });
  if (rc != 0) return rc;
  const std::string resolved = sheardem::resolved_toml(params);
  if (*check) {
    std::fputs(resolved.c_str(), stdout);
    std::printf("\n# memory estimate of this run: %s; this machine has %.0f MiB\n",
                sheardem::estimate_run_memory(params).text().c_str(),
                sheardem::machine_memory_bytes() / double(1 << 20));
    return 0;
  }

  Kokkos::ScopeGuard guard(argc, argv);
  return guarded([&] {
    sheardem::RunOptions opt;
    opt.out_dir = out_dir;
    opt.restart = restart;
    opt.quiet = quiet;
    opt.force_kernel = force_kernel;
    return sheardem::run_simulation(params, resolved, opt);
  });
}
