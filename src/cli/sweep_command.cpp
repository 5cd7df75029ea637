// `sheardem sweep DECK [--jobs J] [--out DIR] [--dry-run] [--quiet] [--set k=v ...]`: the grid of
// a deck's [sweep] section, every (point, seed) run as a child `sheardem run`, seed ensembles of
// the spectra and the index sweep.h5 (src/sweep/, docs/deck.md "[sweep]").
// Exit status: 0 every run complete, 2 bad input (nothing started), 1 some run failed.
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "sweep/runner.hpp"

namespace sheardem::cli {

Command add_sweep_command(CLI::App& parent) {
  auto opt = std::make_shared<sweep::Options>();
  Command c;
  c.app = parent.add_subcommand("sweep", "run the grid of points x seeds of a deck's [sweep] section");
  c.app->add_option("deck", opt->deck_path, "input deck (TOML) with a [sweep] section")->required();
  c.app->add_option("--jobs,-j", opt->jobs, "runs at the same time (default: [sweep] jobs, else 1)")
      ->check(CLI::Range(1, 1024));
  c.app->add_option("--out", opt->out, "sweep output directory (default: output.dir of the deck)");
  c.app->add_flag("--dry-run", opt->dry_run, "validate every point, list the runs and what would be done");
  c.app->add_flag("--quiet", opt->quiet, "print only failures and the closing line");
  c.app->add_option("--set", opt->overrides, "override a deck value of every point: section.key=value (repeatable)");
  c.run = [opt] { return sweep::run_sweep(*opt); };  // DeckError -> exit 2 in main
  return c;
}

}  // namespace sheardem::cli
