#include "deck/schema.hpp"

#include <algorithm>

#include "deck/keys.hpp"

namespace sheardem::deck {

const std::vector<SectionSchema>& schema() {
  // The names of the key tables (keys.cpp): a key not listed there is unknown (with a suggestion).
  static const std::vector<SectionSchema> sections = [] {
    std::vector<SectionSchema> out;
    for (const SectionKeys& t : key_tables()) {
      SectionSchema s{t.name, {}, {}};
      for (const Key& k : t.keys) s.keys.push_back(k.name);
      for (const DerivedKey& d : t.derived) s.derived.push_back(d.name);
      out.push_back(std::move(s));
    }
    return out;
  }();
  return sections;
}

const SectionSchema* find_section(std::string_view name) {
  for (const auto& s : schema())
    if (s.name == name) return &s;
  return nullptr;
}

bool contains(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace sheardem::deck
