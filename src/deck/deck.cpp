// Deck parsing: TOML text -> overrides -> name checks -> typed, range-checked reads -> derived
// values -> checks of any [section.derived] tables. Every failure is one DeckError whose message
// names the file (and line, or the --set override), the key, the value and what is allowed.
#include "deck/deck.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "deck/format.hpp"
#include "deck/show.hpp"
#include "deck/prescan.hpp"
#include "deck/schema.hpp"
#include "deck/suggest.hpp"
#include "spectrum/grid.hpp"

namespace sheardem {

namespace {

using deck::SectionSchema;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Derived step counts above this are surely a unit mistake, and stay exact in a double.
constexpr double kMaxDerivedSteps = 1e13;
constexpr double kDerivedTolerance = 1e-12;  // relative, for [section.derived] checks

// ---- where a value came from --------------------------------------------------------------

struct Context {
  std::string source;
  std::map<std::string, std::string, std::less<>> overrides;  // "section.key" -> "--set" text

  // "deck.toml:12" for a value of the file, "deck.toml: --set 'run.dt=5'" for an override.
  std::string where(std::string_view path, const toml::node* n) const {
    if (auto it = overrides.find(path); it != overrides.end())
      return fmt::format("{}: --set '{}'", source, it->second);
    if (n != nullptr && n->source().begin.line > 0)
      return fmt::format("{}:{}", source, n->source().begin.line);
    return source;
  }
};

// A value as the user wrote it, short enough for a one-line message.
std::string show(const toml::node& n) { return deck::show_node(n); }

// ---- allowed ranges -----------------------------------------------------------------------

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  // "0 < phi < 0.95", "dt > 0", "seed >= 0"
  std::string text(std::string_view key) const {
    std::string s;
    if (lo > -kInf && hi < kInf)
      return fmt::format("{} {} {} {} {}", lo, lo_open ? "<" : "<=", key, hi_open ? "<" : "<=", hi);
    if (lo > -kInf) return fmt::format("{} {} {}", key, lo_open ? ">" : ">=", lo);
    if (hi < kInf) return fmt::format("{} {} {}", key, hi_open ? "<" : "<=", hi);
    return fmt::format("any finite {}", key);
  }
};
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
Range above(double lo) { return {lo, kInf, true, false}; }
Range at_least(double lo) { return {lo, kInf, false, false}; }
Range left_open(double lo, double hi) { return {lo, hi, true, false}; }

// ---- typed reads of one section -----------------------------------------------------------

// One table of the deck ("system", or "system.derived") and the reads of its keys. A key that
// is absent gives the default; a key present with the wrong type or out of range throws.
class Section {
 public:
  Section(const Context& ctx, std::string name, const toml::table* table)
      : ctx_(ctx), name_(std::move(name)), table_(table) {}

  const std::string& name() const { return name_; }
  const toml::table* table() const { return table_; }
  const toml::node* node(std::string_view key) const {
    return table_ == nullptr ? nullptr : table_->get(key);
  }
  bool has(std::string_view key) const { return node(key) != nullptr; }
  bool overridden(std::string_view key) const { return ctx_.overrides.count(path(key)) > 0; }
  std::string path(std::string_view key) const { return fmt::format("{}.{}", name_, key); }
  std::string where(std::string_view key) const { return ctx_.where(path(key), node(key)); }

  // "<where>: [section] key = value: problem; allowed: range"
  [[noreturn]] void fail(std::string_view key, std::string_view problem,
                         std::string_view allowed = {}) const {
    const toml::node* n = node(key);
    std::string msg = n != nullptr
                          ? fmt::format("{}: [{}] {} = {}: {}", where(key), name_, key, show(*n), problem)
                          : fmt::format("{}: [{}] {}: {}", where(key), name_, key, problem);
    if (!allowed.empty()) msg += fmt::format("; allowed: {}", allowed);
    throw DeckError(msg, path(key));
  }

  std::int64_t integer(std::string_view key, std::int64_t fallback, Range r) const {
    const toml::node* n = node(key);
    if (n == nullptr) return fallback;
    const auto* v = n->as_integer();
    if (v == nullptr) fail(key, "expected an integer", r.text(key));
    if (!r.contains(static_cast<double>(v->get()))) fail(key, "out of range", r.text(key));
    return v->get();
  }

  // Integers are accepted for float keys ("strain = 2").
  double real(std::string_view key, double fallback, Range r) const {
    const toml::node* n = node(key);
    if (n == nullptr) return fallback;
    const double x = number(key, *n, r);
    if (!r.contains(x)) fail(key, "out of range", r.text(key));
    return x;
  }

  bool boolean(std::string_view key, bool fallback) const {
    const toml::node* n = node(key);
    if (n == nullptr) return fallback;
    const auto* v = n->as_boolean();
    if (v == nullptr) fail(key, "expected true or false");
    return v->get();
  }

  // `allowed` empty: any non-empty string.
  std::string text(std::string_view key, std::string fallback,
                   const std::vector<std::string_view>& allowed = {}) const {
    const toml::node* n = node(key);
    if (n == nullptr) return fallback;
    const std::string choices = allowed.empty() ? "a non-empty string" : one_of(allowed);
    const auto* v = n->as_string();
    if (v == nullptr) fail(key, "expected a string", choices);
    if (v->get().empty() || (!allowed.empty() && !deck::contains(allowed, v->get())))
      fail(key, "not allowed", choices);
    return v->get();
  }

  std::vector<double> reals(std::string_view key, Range each) const {
    const toml::node* n = node(key);
    if (n == nullptr) return {};
    const auto* a = n->as_array();
    const std::string allowed = fmt::format("an array of numbers, each {}", each.text("x"));
    if (a == nullptr) fail(key, "expected an array of numbers", allowed);
    std::vector<double> xs;
    for (const auto& element : *a) {
      const double x = number(key, element, each, allowed);
      if (!each.contains(x)) fail(key, fmt::format("element {} out of range", x), allowed);
      xs.push_back(x);
    }
    return xs;
  }

 private:
  // A finite number from an integer or float node; NaN and inf are never valid deck values.
  double number(std::string_view key, const toml::node& n, const Range& r,
                std::string_view allowed = {}) const {
    const std::string range = allowed.empty() ? r.text(key) : std::string(allowed);
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    const auto* f = n.as_floating_point();
    if (f == nullptr) fail(key, "expected a number", range);
    if (!std::isfinite(f->get())) fail(key, "not a finite number", range);
    return f->get();
  }

  static std::string one_of(const std::vector<std::string_view>& allowed) {
    std::string s = "one of";
    for (auto a : allowed) s += fmt::format(" \"{}\"", a);
    return s;
  }

  const Context& ctx_;
  std::string name_;
  const toml::table* table_;
};

// ---- TOML text and overrides --------------------------------------------------------------

// "line:column" (1-based) of a byte offset, for messages about raw text.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    column = text[i] == '\n' ? 1 : column + 1;
    line += text[i] == '\n' ? 1 : 0;
  }
  return {line, column};
}

// toml++ parse, its parse_error turned into a DeckError with file:line:column.
toml::table parse_or_throw(std::string_view text, const std::string& source, std::string_view note) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw DeckError(fmt::format("{}:{}:{}: TOML syntax error: {}{}", source, b.line, b.column,
                                e.description(), note),
                    "");
  }
}

// Parse in the three steps of deck/prescan.hpp, so toml++ 3.3 never meets a non-ASCII
// character where its whitespace test has undefined behaviour.
toml::table parse_toml(const std::string& text, const std::string& source) {
  const std::string ascii = deck::ascii_placeholder(text);
  if (ascii != text)
    parse_or_throw(ascii, source,
                   fmt::format(" (where '{}' may stand for a non-ASCII character: those are "
                               "allowed only inside strings and comments)",
                               deck::kPlaceholder));
  if (const auto bad = deck::unsafe_non_ascii(text)) {
    const auto [line, column] = line_column(text, *bad);
    throw DeckError(fmt::format("{}:{}:{}: TOML syntax error: non-ASCII character right after a "
                                "line-ending backslash (toml++ 3.3 cannot read it; escape it as "
                                "\\uXXXX)",
                                source, line, column),
                    "");
  }
  return parse_or_throw(text, source, "");
}

// True when toml++ may safely parse `text` (deck/prescan.hpp), which must then be valid TOML.
bool safe_for_toml(const std::string& text) {
  try {
    static_cast<void>(toml::parse(deck::ascii_placeholder(text)));  // only whether it parses
  } catch (const toml::parse_error&) {
    return false;
  }
  return !deck::unsafe_non_ascii(text);
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    parts.push_back(trim(path.substr(start, dot == std::string_view::npos ? dot : dot - start)));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

// The value of an override as a TOML value; text that is not one (a bare word like `serial`
// or a path like `out/x`) is taken as a string.
toml::table override_value(const std::string& value) {
  const std::string line = "k = " + value;
  if (safe_for_toml(line)) {
    try {
      toml::table t = toml::parse(line);
      if (t.size() == 1 && t.contains("k")) return t;
    } catch (const toml::parse_error&) {
    }
  }
  toml::table t;
  t.insert("k", value);
  return t;
}

// Apply one "section.key=value" to the deck's table, before any validation, and remember it
// so that messages about this key say it came from --set.
void apply_override(toml::table& root, const std::string& text, Context& ctx) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw DeckError(fmt::format("{}: --set: no '=' in override '{}'; expected section.key=value",
                                ctx.source, text),
                    "");
  const std::string path = trim(std::string_view(text).substr(0, eq));
  const std::vector<std::string> parts = split_path(path);
  for (const auto& p : parts)
    if (p.empty())
      throw DeckError(fmt::format("{}: --set: empty name in override '{}'; expected section.key=value",
                                  ctx.source, text),
                      path);
  if (parts.size() < 2) {
    const std::string hint = deck::suggest_section(path);
    throw DeckError(fmt::format("{}: --set: override '{}' has no section; expected section.key=value{}",
                                ctx.source, text,
                                hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)),
                    path);
  }
  toml::table* table = &root;
  std::string prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix += (i ? "." : "") + parts[i];
    auto [it, inserted] = table->insert(parts[i], toml::table{});
    // Messages about a section that only --set created should point at the override.
    if (inserted && i == 0) ctx.overrides.emplace(parts[i], text);
    table = it->second.as_table();
    if (table == nullptr)
      throw DeckError(fmt::format("{}: --set: override '{}': {} is a value, not a table",
                                  ctx.source, text, prefix),
                      prefix);
  }
  toml::table value = override_value(trim(std::string_view(text).substr(eq + 1)));
  value.get("k")->visit([&](auto&& v) { table->insert_or_assign(parts.back(), std::move(v)); });
  ctx.overrides[fmt::format("{}", fmt::join(parts, "."))] = text;
}

// ---- names: unknown sections and keys -----------------------------------------------------

std::string did_you_mean(const std::string& hint) {
  return hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint);
}

void check_table_keys(const Context& ctx, const Section& s, const std::vector<std::string_view>& keys,
                      const SectionSchema* derived_owner) {
  for (auto&& [k, v] : *s.table()) {
    const std::string_view key = k.str();
    if (deck::contains(keys, key)) continue;
    if (derived_owner != nullptr && key == deck::kDerived) {
      if (!v.is_table())
        s.fail(key, "expected a table of derived values", fmt::format("[{}.derived]", s.name()));
      const Section d(ctx, s.path(key), v.as_table());
      check_table_keys(ctx, d, derived_owner->derived, nullptr);
      continue;
    }
    // In a derived table only derived names are plausible; elsewhere any section.key.
    const bool is_derived_table = s.name().find('.') != std::string::npos;
    const std::string hint =
        is_derived_table ? deck::closest(key, std::vector<std::string>(keys.begin(), keys.end()))
                         : deck::suggest_key(s.name(), key);
    throw DeckError(fmt::format("{}: unknown key '{}' in [{}]{}", ctx.where(s.path(key), &v), key,
                                s.name(), did_you_mean(hint)),
                    s.path(key));
  }
}

// Every top-level name must be a known section holding only known keys: a misspelt key must
// never fall back silently to its default.
void check_names(const Context& ctx, const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string_view name = k.str();
    const SectionSchema* schema = deck::find_section(name);
    const std::string hint = did_you_mean(deck::suggest_section(name));
    if (schema == nullptr && v.is_table())
      throw DeckError(fmt::format("{}: unknown section [{}]{}", ctx.where(name, &v), name, hint),
                      std::string(name));
    if (schema == nullptr)
      throw DeckError(fmt::format("{}: unknown key '{}' outside any section{}",
                                  ctx.where(name, &v), name, hint),
                      std::string(name));
    if (!v.is_table())
      throw DeckError(fmt::format("{}: {} = {}: [{}] must be a table (a section), not a value",
                                  ctx.where(name, &v), name, show(v), name),
                      std::string(name));
    if (name == "sweep") continue;  // [sweep]: read by `sheardem sweep` (src/sweep/), never by a run
    const Section s(ctx, std::string(name), v.as_table());
    check_table_keys(ctx, s, schema->keys, schema->derived.empty() ? nullptr : schema);
  }
}

Section section(const Context& ctx, const toml::table& root, std::string_view name) {
  return Section(ctx, std::string(name), root.get_as<toml::table>(name));
}

Section derived_section(const Context& ctx, const Section& owner) {
  const toml::node* n = owner.node(deck::kDerived);
  return Section(ctx, owner.path(deck::kDerived), n == nullptr ? nullptr : n->as_table());
}

// A derived value that overflowed or vanished means the inputs are far outside physical use.
void require_positive_finite(const Section& s, std::string_view blamed_key, std::string_view name,
                             double value) {
  if (!(std::isfinite(value) && value > 0))
    s.fail(blamed_key, fmt::format("gives derived {} = {}, not a positive finite number", name, value),
           "values that keep the derived quantities finite");
}

// ---- sections -----------------------------------------------------------------------------

SystemParams read_system(const Section& s) {
  SystemParams p;
  p.n_particles = s.integer("n_particles", p.n_particles, closed(4, 1e8));
  if (p.n_particles % 2 != 0)
    s.fail("n_particles", "must be even (a 50:50 mixture of small and large disks)",
           "even, 4 <= n_particles <= 100000000");
  p.phi = s.real("phi", p.phi, open(0, 0.95));
  p.diameter_ratio = s.real("diameter_ratio", p.diameter_ratio, closed(1, 3));
  p.seed = static_cast<std::uint64_t>(s.integer("seed", 1, at_least(0)));
  p.relax_steps = s.integer("relax_steps", p.relax_steps, closed(0, 1e9));
  p.relax_overlap = s.real("relax_overlap", p.relax_overlap, left_open(0, 0.5));

  // Mean diameter d_m = (d_small + d_large) / 2 = 1 is the length unit.
  p.d_small = 2.0 / (1.0 + p.diameter_ratio);
  p.d_large = p.diameter_ratio * p.d_small;
  const double half = static_cast<double>(p.n_particles / 2);
  const double disk_area = half * kPi / 4.0 * (p.d_small * p.d_small + p.d_large * p.d_large);
  p.box_length = std::sqrt(disk_area / p.phi);
  return p;
}

[[noreturn]] void contradiction(const Section& s, std::string_view key, std::string_view other,
                                std::string_view allowed) {
  s.fail(key, fmt::format("contradicts {} = {} ({})", other, show(*s.node(other)), s.where(other)),
         allowed);
}

ContactParams read_contact(const Section& s) {
  ContactParams c;
  c.e_n = s.real("e_n", c.e_n, open(0, 1));
  c.t_m = s.real("t_m", c.t_m, above(0));
  const double k_n = s.real("k_n", 0, above(0));
  const double eta_n = s.real("eta_n", 0, above(0));
  c.kt_over_kn = s.real("kt_over_kn", c.kt_over_kn, closed(0, 10));
  c.etat_over_etan = s.real("etat_over_etan", c.etat_over_etan, closed(0, 10));
  c.mu = s.real("mu", c.mu, closed(0, 10));
  c.rotation = s.boolean("rotation", c.rotation);

  // The normal spring is given either as (e_n, t_m) or as (k_n, eta_n), never mixed.
  const char* pairs = "either e_n and/or t_m, or both k_n and eta_n";
  for (auto stiff : {"k_n", "eta_n"})
    for (auto resti : {"e_n", "t_m"})
      if (s.has(stiff) && s.has(resti)) contradiction(s, stiff, resti, pairs);
  if (s.has("k_n") != s.has("eta_n")) {
    const bool no_eta = !s.has("eta_n");
    s.fail(no_eta ? "eta_n" : "k_n",
           no_eta ? "missing eta_n: k_n and eta_n go together" : "missing k_n: k_n and eta_n go together",
           pairs);
  }

  c.given_stiffness = s.has("k_n");
  if (c.given_stiffness) {
    // Underdamped: the contact must rebound, else e_n = 0 and t_m has no collision meaning.
    const double ratio = 2.0 * k_n / (eta_n * eta_n);
    if (!(ratio > 1.0))
      s.fail("eta_n", fmt::format("overdamped contact with k_n = {}: 2 k_n / eta_n^2 = {} must be > 1",
                                  k_n, ratio),
             fmt::format("0 < eta_n < sqrt(2 k_n) = {}", std::sqrt(2.0 * k_n)));
    c.k_n = k_n;
    c.eta_n = eta_n;
    c.t_m = eta_n / k_n;
    c.e_n = restitution_from_stiffness(k_n, eta_n);
    require_positive_finite(s, "eta_n", "t_m", c.t_m);
  } else {
    std::tie(c.k_n, c.eta_n) = stiffness_from_restitution(c.e_n, c.t_m);
    require_positive_finite(s, s.has("t_m") ? "t_m" : "e_n", "k_n", c.k_n);
    require_positive_finite(s, s.has("t_m") ? "t_m" : "e_n", "eta_n", c.eta_n);
  }
  c.k_t = c.kt_over_kn * c.k_n;
  c.eta_t = c.etat_over_etan * c.eta_n;
  return c;
}

ShearParams read_shear(const Section& s) {
  ShearParams p;
  p.rate = s.real("rate", p.rate, closed(0, 1));
  p.sllod = s.boolean("sllod", p.sllod);
  return p;
}

RunParams read_run(const Section& s, const Section& shear, const ContactParams& c, double rate) {
  RunParams r;
  r.dt_max = stability_dt(c);
  if (!(std::isfinite(r.dt_max) && r.dt_max > 0))
    throw DeckError(fmt::format("{}: [contact]: the stability bound dt_max = {} is not a positive "
                                "finite number; check k_n, eta_n, kt_over_kn",
                                s.where("dt"), r.dt_max),
                    "contact.k_n");
  r.dt = s.real("dt", r.dt, above(0));
  if (r.dt > r.dt_max)
    s.fail("dt", fmt::format("above the stability bound dt_max = {} (in t_m) of this contact model",
                             r.dt_max),
           fmt::format("0 < dt <= {}", r.dt_max));
  r.strain = s.real("strain", r.strain, at_least(0));
  r.steps = s.integer("steps", 0, at_least(0));
  if (r.steps > 0) {
    if (s.has("strain")) contradiction(s, "steps", "strain", "either run.strain or run.steps > 0");
    r.given_steps = true;
    r.strain = rate * r.dt * static_cast<double>(r.steps);  // the strain this run reaches
  } else if (rate == 0) {
    shear.fail("rate", "shear.rate = 0 needs run.steps (no strain to reach)", "run.steps > 0");
  } else if (r.strain > 0) {
    // The relative slack keeps rounding (2 / (2.5e-3 * 4e-3) = 200000.00000000003) from adding a step.
    const double steps = std::ceil(r.strain / (rate * r.dt) * (1 - kDerivedTolerance));
    if (!(steps <= kMaxDerivedSteps))
      s.fail("strain", fmt::format("needs {} steps at rate {} and dt {}, more than {}", steps, rate,
                                   r.dt, kMaxDerivedSteps),
             "strain / (rate * dt) <= 1e13");
    r.steps = static_cast<std::int64_t>(steps);
  }
  r.skin = s.real("skin", r.skin, closed(0.01, 2));
  r.reorder_every = s.integer("reorder_every", r.reorder_every, at_least(0));
  r.progress_seconds = s.real("progress_seconds", r.progress_seconds, at_least(0));
  r.backend = s.text("backend", r.backend, {"default", "serial", "openmp", "cuda"});
  return r;
}

OutputParams read_output(const Section& s, std::int64_t steps) {
  OutputParams o;
  o.dir = s.text("dir", o.dir);
  o.timeseries_every = s.integer("timeseries_every", 0, at_least(0));
  if (o.timeseries_every == 0) o.timeseries_every = std::max<std::int64_t>(1, steps / 2000);
  o.snapshot_every = s.integer("snapshot_every", 0, at_least(0));
  o.snapshot_strains = s.reals("snapshot_strains", at_least(0));
  o.checkpoint_every = s.integer("checkpoint_every", 0, at_least(0));
  if (o.checkpoint_every == 0) o.checkpoint_every = std::max<std::int64_t>(1, steps / 10);
  o.energy_budget = s.boolean("energy_budget", o.energy_budget);
  return o;
}

// [spectrum]: the E(k) sampling of the spectrum stage (docs/spectrum.md). grid or k_max (not
// both): grid = 2 ceil(k_max L / (2 pi)). every = 0: ~100 samples in the strain window.
SpectrumParams read_spectrum(const Section& s, const Params& p) {
  SpectrumParams q;
  q.enabled = s.boolean("enabled", q.enabled);
  if (s.has("grid") && s.has("k_max")) contradiction(s, "grid", "k_max", "either grid or k_max");
  q.grid = s.integer("grid", q.grid, closed(4, 4096));
  if (q.grid % 2 != 0) s.fail("grid", "must be even", "an even integer in [4, 4096]");
  if (s.has("k_max")) {
    const double k_max = s.real("k_max", 0, above(0));
    const double n = spectrum::grid_for_k_max(k_max, p.system.box_length);
    if (!(n <= 4096)) s.fail("k_max", fmt::format("needs a grid of {} > 4096 points per axis", n), "k_max <= 2048 (2 pi / L)");
    q.grid = std::max<std::int64_t>(4, static_cast<std::int64_t>(n));
  }
  q.method = s.text("method", q.method, {"fast", "exact"});
  q.tolerance = s.real("tolerance", q.tolerance, closed(1e-14, 1e-1));
  q.strain_min = s.real("strain_min", q.strain_min, at_least(0));
  q.strain_max = s.real("strain_max", q.strain_max, at_least(0));
  if (q.strain_max < q.strain_min)
    s.fail("strain_max", fmt::format("below strain_min = {}", q.strain_min), "strain_max >= strain_min");
  q.every = s.integer("every", 0, at_least(0));
  if (q.every == 0) {
    const double per_strain = p.shear.rate > 0 ? 1.0 / (p.shear.rate * p.run.dt) : 0.0;
    const double window = p.shear.rate > 0 ? (q.strain_max - q.strain_min) * per_strain
                                           : static_cast<double>(p.run.steps);
    q.every = std::max<std::int64_t>(1, std::llround(std::min(window / 100.0, 1e12)));
  }
  q.file = s.text("file", q.file);
  return q;
}

// [theory]: the closure and k-grid of the theory stage (docs/theory.md). The given-coefficient
// keys belong to closure = "given" only (and p0, p_phi, p_theta, eta0 are then required).
TheoryParams read_theory(const Section& s, const Params& p) {
  TheoryParams t;
  t.closure = s.text("closure", t.closure, {"jenkins_richman", "garzo_dufty", "given"});
  t.contact = s.text("contact", t.contact, {"none", "frictional"});
  t.mu_c = s.real("mu_c", t.mu_c, closed(0, 10));
  t.mu_c_from = s.text("mu_c_from", "");
  // Both in one place is a contradiction; `--set theory.mu_c_from=...` on a deck with mu_c (every
  // resolved run deck has one) overrides it, as --set overrides a value.
  if (s.has("mu_c") && s.has("mu_c_from") && s.overridden("mu_c") == s.overridden("mu_c_from"))
    s.fail("mu_c_from", "contradicts mu_c (give one)", "mu_c = number or mu_c_from = \"<run folder or its timeseries.h5>\"");
  if (s.overridden("mu_c") && s.has("mu_c_from") && !s.overridden("mu_c_from")) t.mu_c_from.clear();
  t.mu_c_shift_se = s.real("mu_c_shift_se", t.mu_c_shift_se, closed(-5, 5));
  if (s.has("mu_c_shift_se") && t.mu_c_from.empty())
    s.fail("mu_c_shift_se", "needs mu_c_from (the SE is that of the run's friction)", "mu_c_from = \"<run folder>\"");
  t.omega_block = s.boolean("omega_block", t.omega_block);
  if (!t.mu_c_from.empty() && t.contact != "frictional")
    s.fail("mu_c_from", fmt::format("mu_c is used by contact = \"frictional\" only (contact = \"{}\")", t.contact),
           "contact = \"frictional\" with mu_c_from, or no mu_c_from");
  t.phi0 = s.real("phi0", p.system.phi, open(0, 1));
  t.eps = s.real("eps", p.shear.rate, closed(0, 1));
  t.theta0 = s.real("theta0", t.theta0, at_least(0));
  t.a0_over_kn = s.real("a0_over_kn", t.a0_over_kn, at_least(0));
  t.phi_c = s.real("phi_c", t.phi_c, open(0, 1));
  t.phi_inf = s.real("phi_inf", t.phi_inf, open(0, 1));
  if (!(t.phi_inf > t.phi_c)) s.fail("phi_inf", fmt::format("not above phi_c = {}", t.phi_c), "phi_c < phi_inf < 1");
  const bool given = t.closure == "given";
  const std::pair<std::string_view, double*> coefficients[] = {
      {"p0", &t.p0}, {"p_phi", &t.p_phi}, {"p_theta", &t.p_theta}, {"eta0", &t.eta0},
      {"eta_phi", &t.eta_phi}, {"eta_theta", &t.eta_theta}, {"xi0", &t.xi0},
      {"kappa0", &t.kappa0}, {"omega_phi", &t.omega_phi}, {"omega_theta", &t.omega_theta}};
  for (const auto& [key, value] : coefficients) {
    if (!given && s.has(key)) s.fail(key, "a given coefficient needs closure = \"given\"", "closure = \"given\"");
    *value = s.real(key, 0.0, Range{});
  }
  if (given) {
    for (std::string_view key : {"p0", "p_phi", "p_theta", "eta0"})
      if (!s.has(key)) s.fail(key, fmt::format("missing {}: closure = \"given\" needs p0, p_phi, p_theta and eta0", key));
    if (!(t.p0 * t.p_theta + t.phi0 * t.phi0 * t.p_phi > 0))
      s.fail("p_phi", "J^2 = p0 p_theta + phi0^2 p_phi must be > 0 (C9)", "p0 p_theta + phi0^2 p_phi > 0");
    if (!(t.eta0 > 0)) s.fail("eta0", "out of range", "eta0 > 0");
  }
  t.box_length = s.real("box_length", p.system.box_length, above(0));
  t.n_modes = s.integer("n_modes", t.n_modes, closed(1, 2048));
  t.fd_step = s.real("fd_step", t.fd_step, closed(1e-10, 1e-2));
  t.noise = s.text("noise", t.noise, {"fdt", "shear_stress", "fdt+shear_stress"});
  t.noise_shear_amplitude = s.real("noise_shear_amplitude", t.noise_shear_amplitude, closed(0, 1e6));
  t.fluctuation_k_step = s.real("fluctuation_k_step", t.fluctuation_k_step, left_open(0, 0.5));
  t.file = s.text("file", t.file);
  return t;
}

// [section.derived] tables (written by resolved_toml) are checks, not inputs: each value given
// must equal the one derived here.
void check_derived(const Section& d, const std::vector<std::pair<std::string_view, double>>& values) {
  for (const auto& [key, computed] : values) {
    if (!d.has(key)) continue;
    const double given = d.real(key, 0, Range{});
    const double scale = std::max(std::abs(given), std::abs(computed));
    if (std::abs(given - computed) > kDerivedTolerance * scale)
      d.fail(key,
             fmt::format("derived value {} = {} does not match {} computed from the inputs",
                         d.path(key), given, computed),
             "the computed value (delete the derived table after editing inputs)");
  }
}

void check_all_derived(const Context& ctx, const toml::table& root, const Params& p) {
  const auto& s = p.system;
  const auto& c = p.contact;
  check_derived(derived_section(ctx, section(ctx, root, "system")),
                {{"d_small", s.d_small}, {"d_large", s.d_large}, {"box_length", s.box_length}});
  check_derived(derived_section(ctx, section(ctx, root, "contact")),
                {{"k_n", c.k_n}, {"eta_n", c.eta_n}, {"e_n", c.e_n}, {"t_m", c.t_m}, {"k_t", c.k_t},
                 {"eta_t", c.eta_t}});
  check_derived(derived_section(ctx, section(ctx, root, "run")),
                {{"dt_max", p.run.dt_max},
                 {"steps", static_cast<double>(p.run.steps)},
                 {"strain", p.run.strain}});
}

}  // namespace

// ---- physics helpers ----------------------------------------------------------------------

// Linear spring-dashpot between two disks of mass m = 1 (reduced mass 1/2): the damped
// oscillator gives e_n = exp(-pi / sqrt(2 k_n / eta_n^2 - 1)), and t_m = eta_n / k_n. With
// a = (pi / ln e_n)^2 + 1 = 2 k_n / eta_n^2: k_n = 2 / (a t_m^2), eta_n = k_n t_m.
std::pair<double, double> stiffness_from_restitution(double e_n, double t_m) {
  const double q = kPi / std::log(e_n);
  const double a = q * q + 1.0;
  const double k_n = 2.0 / (a * t_m * t_m);
  return {k_n, k_n * t_m};
}

// The inverse; 0 for a critically or over-damped contact (2 k_n / eta_n^2 <= 1: no rebound).
double restitution_from_stiffness(double k_n, double eta_n) {
  const double ratio = 2.0 * k_n / (eta_n * eta_n);
  if (!(ratio > 1.0)) return 0.0;
  return std::exp(-kPi / std::sqrt(ratio - 1.0));
}

// Largest stable velocity-Verlet step for the stiffest mode. Per contact: omega_n^2 = k_n / m_eff
// = 2 k_n; tangential omega_t^2 = k_t (2 for translation + 4 for rotation of a disk with
// I = m d^2 / 8 at contact radius d/2, i.e. 6 with spins, 2 without), 0 when mu = 0 (no
// tangential spring). A disk has at most 6 contacts at once, so by Gershgorin
// omega_max^2 <= 6 max(omega_n^2, omega_t^2). For a damped oscillator the explicit scheme is
// stable for omega dt <= 2 (sqrt(1 + zeta^2) - zeta), zeta = eta_n / (2 sqrt(k_n m_eff)).
double stability_dt(const ContactParams& c) {
  const double omega_n2 = 2.0 * c.k_n;
  const double omega_t2 = c.mu > 0 ? c.k_t * (c.rotation ? 6.0 : 2.0) : 0.0;
  const double omega_max = std::sqrt(6.0 * std::max(omega_n2, omega_t2));
  const double zeta = c.eta_n / (2.0 * std::sqrt(0.5 * c.k_n));
  return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta) / omega_max;
}

// ---- entry points -------------------------------------------------------------------------

Params parse_deck(const std::string& toml_text, const std::string& source,
                  const std::vector<std::string>& overrides) {
  Context ctx{source, {}};
  toml::table root = parse_toml(toml_text, source);
  for (const auto& o : overrides) apply_override(root, o, ctx);
  check_names(ctx, root);

  Params p;
  p.source = source;
  const Section shear = section(ctx, root, "shear");
  p.system = read_system(section(ctx, root, "system"));
  p.contact = read_contact(section(ctx, root, "contact"));
  p.shear = read_shear(shear);
  p.run = read_run(section(ctx, root, "run"), shear, p.contact, p.shear.rate);
  p.output = read_output(section(ctx, root, "output"), p.run.steps);
  // [spectrum]: read here by the spectrum stage
  p.spectrum = read_spectrum(section(ctx, root, "spectrum"), p);
  // [theory]: read here by the theory stage
  p.theory = read_theory(section(ctx, root, "theory"), p);
  check_all_derived(ctx, root, p);
  return p;
}

Params load_deck(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeckError(fmt::format("{}: cannot open the deck file", path), "");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw DeckError(fmt::format("{}: cannot read the deck file", path), "");
  return parse_deck(text.str(), path, overrides);
}

}  // namespace sheardem
