// Inside the deck parser: where a value came from (file line or --set override), and the typed,
// range-checked reads of one TOML table, whose failures are the DeckError messages of
// docs/deck.md: "<where>: [section] key = value: problem; allowed: range".
#pragma once
#include <toml++/toml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "deck/keys.hpp"

namespace sheardem::deck {

struct Context {
  std::string source;
  std::map<std::string, std::string, std::less<>> overrides;  // "section.key" -> "--set" text

  // "deck.toml:12" for a value of the file, "deck.toml: --set 'run.dt=5'" for an override.
  std::string where(std::string_view path, const toml::node* n) const;
};

// One table of the deck ("system", or "system.derived") and the reads of its keys. A key that
// is absent gives the fallback; a key present with the wrong type or out of range throws.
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
  std::string path(std::string_view key) const;  // "section.key"
  std::string where(std::string_view key) const { return ctx_.where(path(key), node(key)); }

  // "<where>: [section] key = value: problem; allowed: range"
  [[noreturn]] void fail(std::string_view key, std::string_view problem, std::string_view allowed = {}) const;
  // "[section] key = value: contradicts other = value (where)"
  [[noreturn]] void contradiction(std::string_view key, std::string_view other, std::string_view allowed) const;

  std::int64_t integer(std::string_view key, std::int64_t fallback, Range r) const;
  double real(std::string_view key, double fallback, Range r) const;  // integers accepted ("strain = 2")
  bool boolean(std::string_view key, bool fallback) const;
  // `allowed` empty: any non-empty string.
  std::string text(std::string_view key, std::string fallback, const std::vector<std::string_view>& allowed = {}) const;
  std::vector<double> reals(std::string_view key, Range each) const;

  // The value of `key` as its table entry says (type, range or choices); the key must be present.
  Value read(const Key& key) const;

 private:
  double number(std::string_view key, const toml::node& n, const Range& r, std::string_view allowed = {}) const;

  const Context& ctx_;
  std::string name_;
  const toml::table* table_;
};

Section section(const Context& ctx, const toml::table& root, std::string_view name);
Section derived_section(const Context& ctx, const Section& owner);  // its [owner.derived] table

// Walks the section's key table: every key present is read, checked and stored in `p`; a key
// left out keeps its default, p's value.
void read_keys(const Section& s, const SectionKeys& keys, Params& p);

// Every top-level name must be a known section holding only known keys (else "did you mean"):
// a misspelt key must never fall back silently to its default.
void check_names(const Context& ctx, const toml::table& root);

}  // namespace sheardem::deck
