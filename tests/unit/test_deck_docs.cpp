// docs/deck.md against the key tables (src/deck/keys.cpp), both ways: every key of every table
// has its row in the section's table of docs/deck.md, with the right type, and every key
// documented there is a key of the table. Derived keys must be named in the section's
// "Derived (`[name.derived]`)" paragraph.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "deck/keys.hpp"

namespace sheardem {
namespace {

struct Documented {
  std::map<std::string, std::map<std::string, std::string>> keys;  // section -> key -> type cell
  std::map<std::string, std::string> derived_text;                 // section -> its Derived paragraph
};

std::vector<std::string> backticked(const std::string& s) {
  std::vector<std::string> out;
  static const std::regex tick("`([^`]*)`");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tick); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row.substr(1));
  std::string c;
  while (std::getline(in, c, '|')) {
    const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
  }
  return out;
}

// A "## `[name]`..." heading starts the keys of section `name`; any other "## " heading ends
// them ("###" subsections do not). In a section, a table row "| `key` | type | ..." documents
// the keys of its first cell (several keys may share a row); a quoted name ("section.key" of
// [sweep]) is a pattern, not a key.
Documented parse_docs(const std::string& text) {
  Documented d;
  std::string section, paragraph_of;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) {
      static const std::regex heading(R"(^## `\[([a-z_]+)\]`[^`]*$)");
      std::smatch m;
      section = std::regex_search(line, m, heading) ? m[1].str() : "";
      paragraph_of.clear();
      continue;
    }
    if (section.empty()) continue;
    if (line.rfind("| `", 0) == 0) {
      const auto c = cells(line);
      for (const auto& key : backticked(c.at(0)))
        if (!key.empty() && key.front() != '"') d.keys[section][key] = c.size() > 1 ? c[1] : "";
    }
    if (line.find("`[" + section + ".derived]`") != std::string::npos) paragraph_of = section;
    if (line.empty()) paragraph_of.clear();
    if (!paragraph_of.empty()) d.derived_text[section] += line + "\n";
  }
  return d;
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(DeckDocs, ParserReadsRowsHeadingsAndDerivedParagraphs) {
  const Documented d = parse_docs(
      "## `[a]`: first\n\n| key | type |\n|---|---|\n| `x` | float | 1 |\n| `y`, `z` | integer |\n"
      "| `\"s.k\"` | list |\n\nDerived (`[a.derived]`): `u = 2 x`,\n`v`.\n\nnot `w`\n"
      "### `[a] x`\n| `q` | bool |\n## Values\n| `n` | float |\n## `[b]`, `[c]`\n| `m` | float |\n");
  const std::map<std::string, std::string> a = {{"x", "float"}, {"y", "integer"}, {"z", "integer"}, {"q", "bool"}};
  EXPECT_EQ(d.keys.at("a"), a);
  EXPECT_EQ(d.keys.size(), 1u);  // "## Values" and a two-section heading start no key table
  EXPECT_EQ(d.derived_text.at("a"), "Derived (`[a.derived]`): `u = 2 x`,\n`v`.\n");
}

TEST(DeckDocs, EveryTableKeyIsDocumentedAndEveryDocumentedKeyIsInATable) {
  const std::string path = std::string(SHEARDEM_SOURCE_DIR) + "/docs/deck.md";
  const std::string text = read(path);
  ASSERT_FALSE(text.empty()) << path;
  const Documented d = parse_docs(text);
  for (const auto& t : deck::key_tables()) {
    const std::string section(t.name);
    const auto documented = d.keys.find(section);
    ASSERT_NE(documented, d.keys.end()) << path << ": no \"## `[" << section << "]`\" section with a key table";
    for (const auto& k : t.keys) {
      const auto row = documented->second.find(std::string(k.name));
      if (row == documented->second.end()) {
        ADD_FAILURE() << path << ": [" << section << "] " << k.name << " is in src/deck/keys.cpp but not documented";
        continue;
      }
      if (t.in_run_deck) {
        EXPECT_EQ(row->second, deck::type_name(k.type)) << path << ": type of [" << section << "] " << k.name;
      }
    }
    for (const auto& [key, type] : documented->second) {
      EXPECT_NE(deck::find_key(t, key), nullptr)
          << path << ": [" << section << "] " << key << " is documented but not a key of src/deck/keys.cpp";
    }
    for (const auto& k : t.derived) {
      const auto paragraph = d.derived_text.find(section);
      bool named = false;
      if (paragraph != d.derived_text.end())
        for (const auto& word : backticked(paragraph->second))
          named = named || word == k.name || word.rfind(std::string(k.name) + " ", 0) == 0;
      EXPECT_TRUE(named) << path << ": [" << section << ".derived] " << k.name
                         << " is not named in the \"Derived (`[" << section << ".derived]`)\" paragraph";
    }
  }
  for (const auto& [section, keys] : d.keys) {
    EXPECT_NE(deck::find_keys(section), nullptr) << path << ": section [" << section << "] is documented but has no key table";
  }
}

}  // namespace
}  // namespace sheardem
