#include "deck/toml_input.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "deck/deck.hpp"
#include "deck/prescan.hpp"

namespace sheardem::deck {

namespace {

// "line:column" (1-based) of a byte offset, for messages about raw text.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    column = text[i] == '\n' ? 1 : column + 1;
    line += text[i] == '\n' ? 1 : 0;
  }
  return {line, column};
}

// toml++ parse, its parse_error turned into a DeckError with file:line:column.
toml::table parse_or_throw(std::string_view text, const std::string& source, std::string_view note) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw DeckError(fmt::format("{}:{}:{}: TOML syntax error: {}{}", source, b.line, b.column,
                                e.description(), note),
                    "");
  }
}

}  // namespace

std::string read_deck_file(const std::string& path) {
  // A directory opens and reads as an empty deck, a FIFO blocks the open: only a regular file is
  // a deck (checked before opening), and a deck is text of at most kMaxDeckBytes.
  constexpr std::uintmax_t kMaxDeckBytes = 16u << 20;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw DeckError(fmt::format("{}: cannot open the deck file (no such file)", path), "");
  if (!std::filesystem::is_regular_file(status))
    throw DeckError(fmt::format("{}: is {}, not a deck file (a regular TOML file)", path,
                                std::filesystem::is_directory(status) ? "a directory"
                                : std::filesystem::is_fifo(status)    ? "a FIFO"
                                                                      : "a special file"),
                    "");
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxDeckBytes)
    throw DeckError(fmt::format("{}: {} bytes: not a deck (allowed: at most {} bytes)", path, size, kMaxDeckBytes), "");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeckError(fmt::format("{}: cannot open the deck file", path), "");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw DeckError(fmt::format("{}: cannot read the deck file", path), "");
  return text.str();
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  const std::string ascii = ascii_placeholder(text);
  if (ascii != text)
    parse_or_throw(ascii, source,
                   fmt::format(" (where '{}' may stand for a non-ASCII character: those are "
                               "allowed only inside strings and comments)",
                               kPlaceholder));
  if (const auto bad = unsafe_non_ascii(text)) {
    const auto [line, column] = line_column(text, *bad);
    throw DeckError(fmt::format("{}:{}:{}: TOML syntax error: non-ASCII character right after a "
                                "line-ending backslash (toml++ 3.3 cannot read it; escape it as "
                                "\\uXXXX)",
                                source, line, column),
                    "");
  }
  return parse_or_throw(text, source, "");
}

bool safe_for_toml(const std::string& text) {
  try {
    static_cast<void>(toml::parse(ascii_placeholder(text)));  // only whether it parses
  } catch (const toml::parse_error&) {
    return false;
  }
  return !unsafe_non_ascii(text);
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    parts.push_back(trim(path.substr(start, dot == std::string_view::npos ? dot : dot - start)));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

std::string override_key(std::string_view override_text) {
  return fmt::format("{}", fmt::join(split_path(override_text.substr(0, override_text.find('='))), "."));
}

}  // namespace sheardem::deck
