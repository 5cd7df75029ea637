#include "deck/prescan.hpp"

namespace sheardem::deck {

namespace {

enum class State { Normal, Comment, Basic, Literal, MultiBasic, MultiLiteral };

bool non_ascii(char c) { return static_cast<unsigned char>(c) >= 0x80; }

std::size_t run_of(std::string_view text, std::size_t i, char c) {
  std::size_t n = 0;
  while (i + n < text.size() && text[i + n] == c) ++n;
  return n;
}

// At a run of quotes inside a multi-line string: 3 close it ("""" and """"" end with one or two
// quotes in the content). Returns the index of the run's last consumed quote.
std::size_t multiline_quotes(std::string_view text, std::size_t i, State& state) {
  const std::size_t n = run_of(text, i, text[i]);
  if (n < 3) return i + n - 1;
  state = State::Normal;
  return i + (n > 5 ? 5 : n) - 1;
}

}  // namespace

std::string ascii_placeholder(std::string_view text) {
  std::string out(text);
  // A leading UTF-8 byte-order mark stays: toml++ drops it before parsing.
  const std::size_t start = out.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  for (std::size_t i = start; i < out.size(); ++i)
    if (non_ascii(out[i])) out[i] = kPlaceholder;
  return out;
}

std::optional<std::size_t> unsafe_non_ascii(std::string_view text) {
  State state = State::Normal;
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte-order mark is fine
  for (; i < text.size(); ++i) {
    const char c = text[i];
    switch (state) {
      case State::Normal:
        if (non_ascii(c)) return i;
        if (c == '#') state = State::Comment;
        if (c == '"' || c == '\'') {
          const bool multi = run_of(text, i, c) >= 3;
          state = c == '"' ? (multi ? State::MultiBasic : State::Basic)
                           : (multi ? State::MultiLiteral : State::Literal);
          if (multi) i += 2;
        }
        break;
      case State::Comment:
        if (c == '\n') state = State::Normal;
        break;
      case State::Basic:
        if (c == '\\') ++i;  // the escaped character cannot end the string
        else if (c == '"' || c == '\n') state = State::Normal;
        break;
      case State::Literal:
        if (c == '\'' || c == '\n') state = State::Normal;
        break;
      case State::MultiBasic:
        if (c == '\\') {
          // A line-ending backslash: toml++ skips the following whitespace, testing each
          // character, so the first one after it must not be non-ASCII.
          std::size_t j = i + 1;
          while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r')) ++j;
          if (j < text.size() && text[j] == '\n') {
            while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r' ||
                                       text[j] == '\n'))
              ++j;
            if (j < text.size() && non_ascii(text[j])) return j;
            i = j - 1;
          } else {
            ++i;  // an ordinary escape
          }
        } else if (c == '"') {
          i = multiline_quotes(text, i, state);
        }
        break;
      case State::MultiLiteral:
        if (c == '\'') i = multiline_quotes(text, i, state);
        break;
    }
  }
  return std::nullopt;
}

}  // namespace sheardem::deck
