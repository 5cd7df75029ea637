// [sweep]: the section, the grid and the validated deck of every (point, seed) run. The point
// decks are made with the deck parser's own override machinery, so a point is valid exactly when
// `sheardem run DECK --set <key>=<value> ...` would accept it.
#include "sweep/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <toml++/toml.h>
#include <utility>

#include "deck/deck.hpp"
#include "deck/format.hpp"
#include "deck/keys.hpp"
#include "deck/show.hpp"
#include "deck/schema.hpp"
#include "deck/suggest.hpp"
#include "deck/toml_input.hpp"

namespace sheardem::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string line_of(const std::string& source, const toml::node& n) {
  return n.source().begin.line > 0 ? fmt::format("{}:{}", source, n.source().begin.line) : source;
}

// A node as the user wrote it, on one short line.
std::string show(const toml::node& n) { return deck::show_node(n); }

// "deck.toml:3: [sweep] "system.phi" = [0.84, 0.84]: problem; allowed: ..."
[[noreturn]] void fail(const std::string& source, const std::string& key, const toml::node& n,
                       std::string_view problem, std::string_view allowed = {}) {
  const std::string name = key.find('.') == std::string::npos ? key : deck::toml_string(key);  // seeds, "system.phi"
  std::string msg = fmt::format("{}: [sweep] {} = {}: {}", line_of(source, n), name, show(n), problem);
  if (!allowed.empty()) msg += fmt::format("; allowed: {}", allowed);
  throw DeckError(msg, "sweep." + key);
}

// Directory names keep letters, digits and . + -; anything else becomes '-'.
std::string path_safe(std::string_view s) {
  std::string out;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '+' || c == '-';
    out += ok ? c : '-';
  }
  return out;
}

bool same_value(const Value& a, const Value& b) {
  if (!std::isnan(a.number) || !std::isnan(b.number)) return a.number == b.number;
  return a.toml == b.toml;
}

// The key must be an input key of a run deck: one that `--set` sets and the parser reads.
void check_deck_key(const std::string& source, const std::string& key, const toml::node& n) {
  const auto dot = key.find('.');
  const std::string section = key.substr(0, dot), name = dot == std::string::npos ? "" : key.substr(dot + 1);
  const auto* s = deck::find_section(section);
  if (key == "system.seed")
    fail(source, key, n, "the seed is swept by `seeds = [...]` (values of system.seed, averaged over)",
         "seeds = [1, 2, 3]");
  if (key == "output.dir")
    fail(source, key, n, "output.dir cannot be swept: the sweep names every run's folder",
         "<output.dir>/<point>/seed<k> (give the sweep's folder with output.dir or --out)");
  if (s == nullptr || section == "sweep" || !deck::contains(s->keys, name)) {
    const std::string hint = deck::suggest_section(key);
    fail(source, key, n,
         fmt::format("not a deck key{}",
                     hint.find('.') != std::string::npos ? fmt::format("; did you mean '{}'?", hint) : ""),
         "\"section.key\" = [values] for an input key of docs/deck.md, seeds = [...], jobs = J");
  }
}

Parameter read_parameter(const std::string& source, const std::string& key, const toml::node& n) {
  check_deck_key(source, key, n);
  Parameter p;
  p.key = key;
  p.name = key.substr(key.find('.') + 1);
  const auto* a = n.as_array();
  const char* allowed = "a non-empty list of distinct numbers, strings or booleans";
  if (a == nullptr) fail(source, key, n, "expected a list of values", allowed);
  if (a->empty()) fail(source, key, n, "empty list of values", allowed);
  for (const auto& e : *a) {
    Value v{"", "", kNaN};
    if (const auto* i = e.as_integer()) {
      v.toml = v.label = fmt::format("{}", i->get());
      v.number = double(i->get());
    } else if (const auto* f = e.as_floating_point()) {
      if (!std::isfinite(f->get())) fail(source, key, n, fmt::format("value {} is not a finite number", f->get()), allowed);
      v.toml = deck::toml_real(f->get());
      v.label = fmt::format("{}", f->get());
      v.number = f->get();
    } else if (const auto* s = e.as_string()) {
      v.toml = deck::toml_string(s->get());
      v.label = path_safe(s->get());
    } else if (const auto* b = e.as_boolean()) {
      v.toml = v.label = b->get() ? "true" : "false";
    } else {
      fail(source, key, n, fmt::format("value {} is not a number, string or boolean", show(e)), allowed);
    }
    for (const auto& w : p.values)
      if (same_value(v, w)) fail(source, key, n, fmt::format("duplicate value {}", show(e)), allowed);
    p.values.push_back(std::move(v));
  }
  return p;
}

std::vector<std::uint64_t> read_seeds(const std::string& source, const toml::node& n) {
  const char* allowed = "a non-empty list of distinct integers >= 1 (values of system.seed)";
  const auto* a = n.as_array();
  if (a == nullptr) fail(source, "seeds", n, "expected a list of seeds", allowed);
  if (a->empty()) fail(source, "seeds", n, "empty list of seeds", allowed);
  std::vector<std::uint64_t> seeds;
  for (const auto& e : *a) {
    const auto* i = e.as_integer();
    if (i == nullptr) fail(source, "seeds", n, fmt::format("seed {} is not an integer", show(e)), allowed);
    if (i->get() < 1) fail(source, "seeds", n, fmt::format("seed {} is not positive", i->get()), allowed);
    const auto seed = static_cast<std::uint64_t>(i->get());
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      fail(source, "seeds", n, fmt::format("duplicate seed {}", seed), allowed);
    seeds.push_back(seed);
  }
  return seeds;
}

int read_jobs(const std::string& source, const toml::node& n) {
  const deck::Range range = deck::find_key(*deck::find_keys("sweep"), "jobs")->range;  // keys.cpp
  const std::string allowed = fmt::format("an integer, {}", range.text("jobs"));
  const auto* i = n.as_integer();
  if (i == nullptr) fail(source, "jobs", n, "expected an integer", allowed);
  if (!range.contains(static_cast<double>(i->get()))) fail(source, "jobs", n, "out of range", allowed);
  return int(i->get());
}

}  // namespace

Spec parse_spec(const std::string& text, const std::string& source) {
  const toml::table root = deck::parse_toml(text, source);
  Spec spec;
  const toml::node* node = root.get("sweep");
  if (node == nullptr) return spec;
  spec.present = true;
  const toml::table* table = node->as_table();
  if (table == nullptr)
    throw DeckError(fmt::format("{}: sweep = {}: [sweep] must be a table (a section), not a value",
                                line_of(source, *node), show(*node)),
                    "sweep");
  // Quoted keys ("system.phi" = [...]) and dotted ones (system.phi = [...]) alike, in deck order.
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (auto&& [k, v] : *table) {
    if (const auto* sub = v.as_table())
      for (auto&& [k2, v2] : *sub) entries.emplace_back(fmt::format("{}.{}", k.str(), k2.str()), &v2);
    else
      entries.emplace_back(std::string(k.str()), &v);
  }
  auto position = [](const toml::node* n) {
    return std::make_pair(n->source().begin.line, n->source().begin.column);
  };
  std::stable_sort(entries.begin(), entries.end(),
                   [&](const auto& a, const auto& b) { return position(a.second) < position(b.second); });
  for (const auto& [key, n] : entries) {
    if (key == "seeds")
      spec.seeds = read_seeds(source, *n);
    else if (key == "jobs")
      spec.jobs = read_jobs(source, *n);
    else
      spec.parameters.push_back(read_parameter(source, key, *n));
  }
  // Names without the section, unless two swept keys share one (then the full key for both).
  for (auto& p : spec.parameters) {
    const auto same = std::count_if(spec.parameters.begin(), spec.parameters.end(), [&](const Parameter& q) {
      return q.key.substr(q.key.find('.') + 1) == p.key.substr(p.key.find('.') + 1);
    });
    if (same > 1) p.name = p.key;
  }
  return spec;
}

bool has_sweep(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const std::string key = deck::override_key(o);
    if (key == "sweep" || key.rfind("sweep.", 0) == 0) return true;
  }
  return deck::parse_toml(text, source).contains("sweep");
}

void refuse_sweep_deck(const std::string& path, const std::vector<std::string>& overrides) {
  if (!has_sweep(deck::read_deck_file(path), path, overrides)) return;
  throw DeckError(fmt::format("{}: the deck has a [sweep] section: run its points with `sheardem sweep {}` "
                              "(`sheardem sweep {} --dry-run` lists them); `sheardem run` runs one deck",
                              path, path, path),
                  "sweep");
}

std::vector<Point> expand(const Spec& spec) {
  std::vector<Point> points;
  std::vector<std::size_t> index(spec.parameters.size(), 0);
  for (;;) {
    Point pt;
    pt.index = index;
    std::vector<std::string> pieces;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const Parameter& par = spec.parameters[k];
      const Value& v = par.values[index[k]];
      pieces.push_back(fmt::format("{}={}", par.name, v.label));
      pt.overrides.push_back(fmt::format("{}={}", par.key, v.toml));
    }
    pt.name = pieces.empty() ? "point" : fmt::format("{}", fmt::join(pieces, "_"));
    for (const auto& q : points)
      if (q.name == pt.name)
        throw DeckError(fmt::format("[sweep]: two points get the folder name '{}' (values that differ only in "
                                    "characters other than letters, digits and . + -); make them distinct",
                                    pt.name),
                        "sweep." + spec.parameters.front().key);
    points.push_back(std::move(pt));
    // Next index, last parameter fastest.
    std::size_t k = index.size();
    while (k > 0) {
      --k;
      if (++index[k] < spec.parameters[k].values.size()) break;
      index[k] = 0;
      if (k == 0) return points;
    }
    if (index.empty()) return points;
  }
}

Plan make_plan_from_text(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides, const std::string& out) {
  Plan plan;
  plan.deck_path = source;
  plan.deck_text = text;
  plan.spec = parse_spec(text, source);
  for (const auto& o : overrides) {
    const std::string key = deck::override_key(o);
    if (key == "sweep" || key.rfind("sweep.", 0) == 0)
      throw DeckError(fmt::format("{}: --set '{}': [sweep] cannot be overridden; edit the deck (or use --jobs J)",
                                  source, o),
                      key);
    for (const auto& p : plan.spec.parameters)
      if (p.key == key)
        throw DeckError(fmt::format("{}: --set '{}': {} is swept in [sweep]; give its values in one place", source,
                                    o, key),
                        key);
    if (key == "system.seed" && !plan.spec.seeds.empty())
      throw DeckError(fmt::format("{}: --set '{}': the seeds are given by [sweep] seeds; give them in one place",
                                  source, o),
                      key);
  }
  plan.points = expand(plan.spec);

  auto point_params = [&](const Point& pt, const std::vector<std::string>& extra, const std::string& what) {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), pt.overrides.begin(), pt.overrides.end());
    all.insert(all.end(), extra.begin(), extra.end());
    try {
      return parse_deck(text, source, all);
    } catch (const DeckError& e) {
      throw DeckError(fmt::format("{} (sweep point {}{})", e.what(), pt.name, what), e.key());
    }
  };
  // The first point without a seed override gives the default seed and the output folder.
  const Params first = point_params(plan.points.front(), {}, "");
  plan.seeds = plan.spec.seeds.empty() ? std::vector<std::uint64_t>{first.system.seed} : plan.spec.seeds;
  plan.out = out.empty() ? first.output.dir : out;
  while (plan.out.size() > 1 && plan.out.back() == '/') plan.out.pop_back();

  for (std::size_t i = 0; i < plan.points.size(); ++i)
    for (const std::uint64_t seed : plan.seeds) {
      Run r;
      r.point = i;
      r.seed = seed;
      r.dir = fmt::format("{}/seed{}", plan.point_dir(i), seed);
      r.params = point_params(plan.points[i], {fmt::format("system.seed={}", seed)}, fmt::format(", seed {}", seed));
      r.params.output.dir = r.dir;
      r.resolved = resolved_toml(r.params);
      plan.runs.push_back(std::move(r));
    }
  return plan;
}

Plan make_plan(const std::string& deck_path, const std::vector<std::string>& overrides, const std::string& out) {
  return make_plan_from_text(deck::read_deck_file(deck_path), deck_path, overrides, out);
}

}  // namespace sheardem::sweep
