#include "deck/suggest.hpp"

#include <algorithm>
#include <numeric>

#include "deck/schema.hpp"

namespace sheardem::deck {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // One row of the dynamic-programming table: row[j] = distance(a[0..i), b[0..j)).
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

namespace {

// A typo changes a few characters; allow about one edit per three characters, at most 3.
std::size_t typo_budget(std::string_view word) {
  return std::clamp<std::size_t>(word.size() / 3 + 1, 1, 3);
}

// The part of a candidate that a bare word is compared with: "run.dt" is matched as "dt".
std::string_view last_component(std::string_view name) {
  const auto dot = name.rfind('.');
  return dot == std::string_view::npos ? name : name.substr(dot + 1);
}

}  // namespace

std::string closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = typo_budget(word) + 1;
  for (const auto& c : candidates) {
    // A dotted word ("run.dt") compares with the whole name, a bare one with the key part.
    const std::string_view target =
        word.find('.') == std::string_view::npos ? last_component(c) : std::string_view(c);
    const std::size_t d = edit_distance(word, target);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

namespace {

// Every "section.key" of the schema except those of `skip`.
void append_qualified_keys(std::vector<std::string>& out, std::string_view skip) {
  for (const auto& s : schema()) {
    if (s.name == skip) continue;
    for (auto k : s.keys) out.push_back(std::string(s.name) + "." + std::string(k));
  }
}

}  // namespace

std::string suggest_key(std::string_view section, std::string_view key) {
  std::vector<std::string> candidates;
  if (const auto* s = find_section(section))
    for (auto k : s->keys) candidates.emplace_back(k);  // own section first: wins ties
  append_qualified_keys(candidates, section);
  return closest(key, candidates);
}

std::string suggest_section(std::string_view name) {
  std::vector<std::string> candidates;
  for (const auto& s : schema()) candidates.emplace_back(s.name);
  append_qualified_keys(candidates, "");
  return closest(name, candidates);
}

}  // namespace sheardem::deck
