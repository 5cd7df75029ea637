// Deck parsing: TOML text -> overrides -> name checks -> each section's key table read (types,
// ranges: keys.cpp) and its rules between keys (rules.cpp) -> checks of any [section.derived]
// tables. Every failure is one DeckError whose message names the file (and line, or the --set
// override), the key, the value and what is allowed.
#include "deck/deck.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include "deck/keys.hpp"
#include "deck/rules.hpp"
#include "deck/section.hpp"
#include "deck/suggest.hpp"
#include "deck/toml_input.hpp"

namespace sheardem {

namespace {

using deck::Context;
using deck::Section;

// The value of an override as a TOML value; text that is not one (a bare word like `serial`
// or a path like `out/x`) is taken as a string.
toml::table override_value(const std::string& value) {
  const std::string line = "k = " + value;
  if (deck::safe_for_toml(line)) {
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
  const std::string path = deck::trim(std::string_view(text).substr(0, eq));
  const std::vector<std::string> parts = deck::split_path(path);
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
  toml::table value = override_value(deck::trim(std::string_view(text).substr(eq + 1)));
  value.get("k")->visit([&](auto&& v) { table->insert_or_assign(parts.back(), std::move(v)); });
  ctx.overrides[fmt::format("{}", fmt::join(parts, "."))] = text;
}

}  // namespace

Params parse_deck(const std::string& toml_text, const std::string& source,
                  const std::vector<std::string>& overrides) {
  Context ctx{source, {}};
  toml::table root = deck::parse_toml(toml_text, source);
  for (const auto& o : overrides) apply_override(root, o, ctx);
  deck::check_names(ctx, root);

  Params p;
  p.source = source;
  // One section: its key table, then its rules (which may use the sections read before it).
  const auto read = [&](std::string_view name) {
    Section s = deck::section(ctx, root, name);
    deck::read_keys(s, *deck::find_keys(name), p);
    return s;
  };
  deck::system_rules(read("system"), p);
  deck::contact_rules(read("contact"), p);
  const Section shear = read("shear");
  deck::run_rules(read("run"), shear, p);
  deck::output_rules(read("output"), p);
  // [spectrum]: read here by the spectrum stage
  deck::spectrum_rules(read("spectrum"), p);
  // [theory]: read here by the theory stage
  deck::theory_rules(read("theory"), p);
  deck::check_derived_tables(ctx, root, p);
  return p;
}

Params load_deck(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_deck(deck::read_deck_file(path), path, overrides);
}

}  // namespace sheardem
