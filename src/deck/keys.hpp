// The deck's keys, one table per section (keys.cpp): name, type, allowed range or choices, the
// unit-and-meaning comment and where the value lives in Params. The tables drive the reading
// and range checks (section.cpp), the known names and suggestions (schema.cpp), the resolved
// deck (resolved.cpp), and tests/unit/test_deck_docs.cpp checks docs/deck.md against them. The
// default of a key is its Params member's initialiser (params.hpp). Rules between keys
// (contradictions, derived values) are code, in rules.cpp.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "deck/params.hpp"

namespace sheardem::deck {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// An interval of allowed values; its text is the "allowed:" part of an error message.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text(std::string_view key) const;  // "0 < phi < 0.95", "dt > 0", "seed >= 0"
};
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range open(double lo, double hi) { return {lo, hi, true, true}; }
inline Range above(double lo) { return {lo, kInf, true, false}; }
inline Range at_least(double lo) { return {lo, kInf, false, false}; }
inline Range left_open(double lo, double hi) { return {lo, hi, true, false}; }

enum class Type { integer, real, boolean, text, reals };

// A key's value, the alternative its Type names (integer: int64_t, real: double, ...).
using Value = std::variant<std::int64_t, double, bool, std::string, std::vector<double>>;

struct Key {
  std::string_view name;
  Type type = Type::real;
  Range range;                            // integer, real; reals: each element
  std::vector<std::string_view> choices;  // text: the allowed values; empty: any non-empty string
  std::string_view comment;               // unit and meaning: the resolved deck's comment
  // Where the value lives in Params; empty for a key only the section's rules read (k_max) or
  // one no Params holds ([sweep]).
  std::function<Value(const Params&)> get;
  std::function<void(Params&, Value)> set;
  // The resolved deck writes the key when this holds (nullptr: always; never without `get`).
  bool (*written)(const Params&) = nullptr;
};

// A value of a [section.derived] table: written by the resolved deck, checked when read back.
struct DerivedKey {
  std::string_view name;
  Type type = Type::real;  // real or integer
  std::string_view comment;
  std::function<double(const Params&)> value;
  bool (*written)(const Params&) = nullptr;  // nullptr: always
};

struct SectionKeys {
  std::string_view name;
  std::string_view comment;  // the resolved deck's section header
  std::vector<Key> keys;
  std::vector<DerivedKey> derived;  // empty: no [name.derived] table
  bool in_run_deck = true;          // false: [sweep], read by src/sweep/ only, never by a run
};

// Every section, in the order the deck is read and the resolved deck written.
const std::vector<SectionKeys>& key_tables();
const SectionKeys* find_keys(std::string_view section);              // nullptr when unknown
const Key* find_key(const SectionKeys& section, std::string_view key);  // nullptr when unknown

std::string_view type_name(Type t);  // "integer", "float", "bool", "string", "array of floats"

}  // namespace sheardem::deck
