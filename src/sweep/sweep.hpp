// Sweeps and ensembles (docs/deck.md "[sweep]", docs/output-format.md "Sweeps"): the [sweep]
// section of a deck, the grid of points it spans, and the validated deck of every (point, seed)
// run. Host code, no Kokkos; the processes that run the points are in sweep/runner.hpp.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "deck/params.hpp"

namespace sheardem::sweep {

// One value of a swept key.
struct Value {
  std::string toml;   // as an override value: "0.84", "2048", "\"serial\"", "true"
  std::string label;  // in the point's directory name: fmt "{}" of the number ("0.0025")
  double number;      // the numeric value; NaN for strings and booleans
};

struct Parameter {
  std::string key;    // full deck key, "system.phi"
  std::string name;   // in directory names: the key without its section ("phi"), or the full
                      // key where two swept keys share that name
  std::vector<Value> values;
};

// The [sweep] section of a deck.
struct Spec {
  bool present = false;               // the deck has a [sweep] section
  std::vector<Parameter> parameters;  // in deck order (line, column)
  std::vector<std::uint64_t> seeds;   // empty: not given (then [system.seed] of the deck)
  int jobs = 1;
};

// Reads [sweep] of a deck's text. Throws DeckError naming "sweep.<key>" for: a key that is not
// an input key of the deck (or is system.seed / output.dir), a value list that is empty, not a
// list, holds a non-scalar or a duplicate; seeds that are not distinct positive integers; jobs
// not an integer >= 1. A deck that is not valid TOML gives the deck parser's syntax error.
Spec parse_spec(const std::string& text, const std::string& source);

// True when the deck text has a [sweep] section or an override names one ("sweep.jobs=2").
bool has_sweep(const std::string& text, const std::string& source,
               const std::vector<std::string>& overrides = {});

// `sheardem run` of a sweep deck: throws a DeckError pointing to `sheardem sweep` when
// has_sweep(); does nothing otherwise.
void refuse_sweep_deck(const std::string& path, const std::vector<std::string>& overrides);

// One point of the grid: a value of every parameter.
struct Point {
  std::string name;                    // directory name: "phi=0.84_rate=0.0025", or "point"
  std::vector<std::size_t> index;      // value index per parameter
  std::vector<std::string> overrides;  // "system.phi=0.84", ... in parameter order
};

// The grid, first parameter outermost (row-major in deck order). Throws DeckError when two
// points would get the same directory name.
std::vector<Point> expand(const Spec& spec);

// One (point, seed) run with its validated parameters.
struct Run {
  std::size_t point = 0;    // index into Plan::points
  std::uint64_t seed = 0;
  std::string dir;          // <out>/<point>/seed<k>
  Params params;            // output.dir = dir
  std::string resolved;     // resolved_toml(params)
};

struct Plan {
  std::string deck_path, deck_text;
  Spec spec;
  std::vector<std::uint64_t> seeds;  // spec.seeds or {system.seed}
  std::vector<Point> points;
  std::string out;                   // sweep output folder
  std::vector<Run> runs;             // point-major, seeds inner
  std::string point_dir(std::size_t p) const { return out + "/" + points[p].name; }
};

// Reads the deck, expands the grid and validates every (point, seed) deck as
// `sheardem run DECK --set ... --set <swept key>=<value> --set system.seed=<k>` would, before
// anything runs. `out` overrides output.dir when not empty. Throws DeckError.
Plan make_plan(const std::string& deck_path, const std::vector<std::string>& overrides,
               const std::string& out);
Plan make_plan_from_text(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides, const std::string& out);

}  // namespace sheardem::sweep
