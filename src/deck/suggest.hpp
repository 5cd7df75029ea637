// "did you mean ...?" for misspelt section and key names (Levenshtein distance).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sheardem::deck {

std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, or "" when none is close enough to be a plausible typo.
// Earlier candidates win ties, so callers list the most likely ones first.
std::string closest(std::string_view word, const std::vector<std::string>& candidates);

// For a key not known in `section`: a key of that section ("phi"), or "section.key" of another
// section when the key was put in the wrong place ("run.dt"). "" when nothing is close.
std::string suggest_key(std::string_view section, std::string_view key);

// For an unknown section name: a section name, or "section.key" when it looks like a key that
// was written outside its section. "" when nothing is close.
std::string suggest_section(std::string_view name);

}  // namespace sheardem::deck
