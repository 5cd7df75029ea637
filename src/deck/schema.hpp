// The deck's key names: which sections exist, which keys each accepts, and which keys its
// [section.derived] check table may hold. Built from the key tables (keys.hpp), which also hold
// the types, ranges and comments; docs/deck.md is the user-facing reference.
#pragma once
#include <string_view>
#include <vector>

namespace sheardem::deck {

struct SectionSchema {
  std::string_view name;
  std::vector<std::string_view> keys;     // input keys
  std::vector<std::string_view> derived;  // keys of [name.derived]; empty: no derived table
};

// Every known section, in the order the resolved deck writes them.
const std::vector<SectionSchema>& schema();
const SectionSchema* find_section(std::string_view name);  // nullptr when unknown
bool contains(const std::vector<std::string_view>& names, std::string_view name);

inline constexpr std::string_view kDerived = "derived";  // name of the derived sub-table

}  // namespace sheardem::deck
