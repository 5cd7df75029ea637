// Typed, range-checked reads of one deck table, the walk of a section's key table, and the
// checks of section and key names.
#include "deck/section.hpp"

#include <fmt/format.h>

#include <cmath>

#include "deck/deck.hpp"
#include "deck/schema.hpp"
#include "deck/show.hpp"
#include "deck/suggest.hpp"

namespace sheardem::deck {

namespace {

std::string one_of(const std::vector<std::string_view>& allowed) {
  std::string s = "one of";
  for (auto a : allowed) s += fmt::format(" \"{}\"", a);
  return s;
}

std::string did_you_mean(const std::string& hint) {
  return hint.empty() ? "" : fmt::format("; did you mean '{}'?", hint);
}

void check_table_keys(const Context& ctx, const Section& s, const std::vector<std::string_view>& keys,
                      const SectionSchema* derived_owner) {
  for (auto&& [k, v] : *s.table()) {
    const std::string_view key = k.str();
    if (contains(keys, key)) continue;
    if (derived_owner != nullptr && key == kDerived) {
      if (!v.is_table())
        s.fail(key, "expected a table of derived values", fmt::format("[{}.derived]", s.name()));
      const Section d(ctx, s.path(key), v.as_table());
      check_table_keys(ctx, d, derived_owner->derived, nullptr);
      continue;
    }
    // In a derived table only derived names are plausible; elsewhere any section.key.
    const bool is_derived_table = s.name().find('.') != std::string::npos;
    const std::string hint = is_derived_table
                                 ? closest(key, std::vector<std::string>(keys.begin(), keys.end()))
                                 : suggest_key(s.name(), key);
    throw DeckError(fmt::format("{}: unknown key '{}' in [{}]{}", ctx.where(s.path(key), &v), key,
                                s.name(), did_you_mean(hint)),
                    s.path(key));
  }
}

}  // namespace

std::string Context::where(std::string_view path, const toml::node* n) const {
  if (auto it = overrides.find(path); it != overrides.end())
    return fmt::format("{}: --set '{}'", source, it->second);
  if (n != nullptr && n->source().begin.line > 0) return fmt::format("{}:{}", source, n->source().begin.line);
  return source;
}

std::string Section::path(std::string_view key) const { return fmt::format("{}.{}", name_, key); }

void Section::fail(std::string_view key, std::string_view problem, std::string_view allowed) const {
  const toml::node* n = node(key);
  std::string msg = n != nullptr
                        ? fmt::format("{}: [{}] {} = {}: {}", where(key), name_, key, show_node(*n), problem)
                        : fmt::format("{}: [{}] {}: {}", where(key), name_, key, problem);
  if (!allowed.empty()) msg += fmt::format("; allowed: {}", allowed);
  throw DeckError(msg, path(key));
}

void Section::contradiction(std::string_view key, std::string_view other, std::string_view allowed) const {
  fail(key, fmt::format("contradicts {} = {} ({})", other, show_node(*node(other)), where(other)), allowed);
}

std::int64_t Section::integer(std::string_view key, std::int64_t fallback, Range r) const {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* v = n->as_integer();
  if (v == nullptr) {
    // an integer literal past int64 reaches here as a string (the --set bare-word rule) or fails
    // in TOML: say the largest integer a deck holds, so the range cannot seem to contradict it
    const auto* s = n->as_string();
    const bool digits = s && !s->get().empty() &&
                        s->get().find_first_not_of("+-0123456789_") == std::string::npos;
    fail(key, digits ? "expected an integer; a deck's integers are at most 9223372036854775807 (2^63 - 1)"
                     : "expected an integer",
         r.text(key) + (digits ? " and <= 9223372036854775807" : ""));
  }
  if (!r.contains(static_cast<double>(v->get()))) fail(key, "out of range", r.text(key));
  return v->get();
}

double Section::real(std::string_view key, double fallback, Range r) const {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const double x = number(key, *n, r);
  if (!r.contains(x)) fail(key, "out of range", r.text(key));
  return x;
}

bool Section::boolean(std::string_view key, bool fallback) const {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* v = n->as_boolean();
  if (v == nullptr) fail(key, "expected true or false");
  return v->get();
}

std::string Section::text(std::string_view key, std::string fallback,
                          const std::vector<std::string_view>& allowed) const {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const std::string choices = allowed.empty() ? "a non-empty string" : one_of(allowed);
  const auto* v = n->as_string();
  if (v == nullptr) fail(key, "expected a string", choices);
  if (v->get().empty() || (!allowed.empty() && !contains(allowed, v->get()))) fail(key, "not allowed", choices);
  return v->get();
}

std::vector<double> Section::reals(std::string_view key, Range each) const {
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

Value Section::read(const Key& k) const {
  switch (k.type) {
    case Type::integer: return integer(k.name, 0, k.range);
    case Type::real: return real(k.name, 0, k.range);
    case Type::boolean: return boolean(k.name, false);
    case Type::text: return text(k.name, "", k.choices);
    case Type::reals: return reals(k.name, k.range);
  }
  return {};
}

// A finite number from an integer or float node; NaN and inf are never valid deck values.
double Section::number(std::string_view key, const toml::node& n, const Range& r, std::string_view allowed) const {
  const std::string range = allowed.empty() ? r.text(key) : std::string(allowed);
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  const auto* f = n.as_floating_point();
  if (f == nullptr) fail(key, "expected a number", range);
  if (!std::isfinite(f->get())) fail(key, "not a finite number", range);
  return f->get();
}

Section section(const Context& ctx, const toml::table& root, std::string_view name) {
  return Section(ctx, std::string(name), root.get_as<toml::table>(name));
}

Section derived_section(const Context& ctx, const Section& owner) {
  const toml::node* n = owner.node(kDerived);
  return Section(ctx, owner.path(kDerived), n == nullptr ? nullptr : n->as_table());
}

void read_keys(const Section& s, const SectionKeys& keys, Params& p) {
  for (const Key& k : keys.keys) {
    if (!s.has(k.name)) continue;
    Value v = s.read(k);
    if (k.set) k.set(p, std::move(v));  // else only checked here: the section's rules read it
  }
}

void check_names(const Context& ctx, const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string_view name = k.str();
    const SectionSchema* schema = find_section(name);
    const std::string hint = did_you_mean(suggest_section(name));
    if (schema == nullptr && v.is_table())
      throw DeckError(fmt::format("{}: unknown section [{}]{}", ctx.where(name, &v), name, hint),
                      std::string(name));
    if (schema == nullptr)
      throw DeckError(fmt::format("{}: unknown key '{}' outside any section{}", ctx.where(name, &v), name, hint),
                      std::string(name));
    if (!v.is_table())
      throw DeckError(fmt::format("{}: {} = {}: [{}] must be a table (a section), not a value",
                                  ctx.where(name, &v), name, show_node(v), name),
                      std::string(name));
    if (name == "sweep") continue;  // [sweep]: read by `sheardem sweep` (src/sweep/), never by a run
    const Section s(ctx, std::string(name), v.as_table());
    check_table_keys(ctx, s, schema->keys, schema->derived.empty() ? nullptr : schema);
  }
}

}  // namespace sheardem::deck
