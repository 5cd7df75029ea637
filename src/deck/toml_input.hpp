// Deck text in: reading the file, parsing it with toml++ safely, and the names of --set
// overrides. Shared by the deck parser and the sweep (src/sweep/sweep.cpp), so both report the
// same problem in the same words.
#pragma once
#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

namespace sheardem::deck {

// The file's text; DeckError "<path>: cannot open the deck file" (or read).
std::string read_deck_file(const std::string& path);

// Parse in the three steps of deck/prescan.hpp, so toml++ 3.3 never meets a non-ASCII
// character where its whitespace test has undefined behaviour. DeckError with file:line:column.
toml::table parse_toml(const std::string& text, const std::string& source);

// True when toml++ may safely parse `text` (deck/prescan.hpp), which must then be valid TOML.
bool safe_for_toml(const std::string& text);

std::string trim(std::string_view s);                       // without leading/trailing blanks and tabs
std::vector<std::string> split_path(std::string_view path);  // "a . b" -> {"a", "b"}
// "section.key" of an override "section . key = value", as the deck parser reads it.
std::string override_key(std::string_view override_text);

}  // namespace sheardem::deck
